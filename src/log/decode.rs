//! [`decode_all`]: every message of a log in a canonical text form, for determinism tests and
//! regression checks ("the same files and seed give the same decoded log, message for message").

use super::read_file::LogBytes;
use super::{Expectation, LogError, EXPECTATION_SCHEMA};
use foxglove::messages as fg;
use serde_json::Value;
use std::path::Path;

/// One message of a log, decoded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DecodedMessage {
    /// Its channel's topic.
    pub topic: String,
    /// Log time in nanoseconds of simulation time.
    pub log_time_ns: u64,
    /// Publish time in nanoseconds.
    pub publish_time_ns: u64,
    /// Its schema's name (`foxglove.SceneUpdate`, `tabletop.Expectation`, ...).
    pub schema: String,
    /// The canonical text of the decoded message: for protobuf, the `Debug` form of the foxglove
    /// schema type (fields in declaration order, floats in shortest round-trip form); for JSON,
    /// compact JSON with object keys sorted.
    pub text: String,
}

/// A decoded message body: the foxglove schema type its schema names, or a JSON value.
#[derive(Clone, Debug, PartialEq)]
pub enum Body {
    /// `foxglove.SceneUpdate`.
    SceneUpdate(fg::SceneUpdate),
    /// `foxglove.PosesInFrame`.
    PosesInFrame(fg::PosesInFrame),
    /// `foxglove.FrameTransforms`.
    FrameTransforms(fg::FrameTransforms),
    /// `foxglove.Log`.
    Log(fg::Log),
    /// Any JSON-encoded message.
    Json(Value),
}

impl Body {
    /// The canonical text of [`DecodedMessage::text`].
    pub fn canonical_text(&self) -> String {
        match self {
            Body::SceneUpdate(m) => format!("{m:?}"),
            Body::PosesInFrame(m) => format!("{m:?}"),
            Body::FrameTransforms(m) => format!("{m:?}"),
            Body::Log(m) => format!("{m:?}"),
            Body::Json(v) => canonical_json(v),
        }
    }
}

/// One message of a log, decoded into its type (for a renderer or a test that looks at poses or
/// readings rather than text).
#[derive(Clone, Debug, PartialEq)]
pub struct LogMessage {
    /// Its channel's topic.
    pub topic: String,
    /// Log time in nanoseconds of simulation time.
    pub log_time_ns: u64,
    /// Publish time in nanoseconds.
    pub publish_time_ns: u64,
    /// Its schema's name.
    pub schema: String,
    /// The decoded body.
    pub body: Body,
}

impl LogMessage {
    /// Log time in seconds of simulation time.
    pub fn time(&self) -> f64 {
        super::nanos_to_seconds(self.log_time_ns)
    }
}

/// Reads and decodes every message of the log at `path`, in file order, with the checks of
/// [`decode_all`].
pub fn read_messages(path: &Path) -> Result<Vec<LogMessage>, LogError> {
    let log = LogBytes::read(path)?;
    log.verify_crcs()?;
    let mut out = Vec::new();
    for (index, m) in log.messages()?.enumerate() {
        let m = m.map_err(|e| log.mcap_error(&format!("read message {index}"), e))?;
        let schema = m
            .channel
            .schema
            .as_ref()
            .map(|s| s.name.clone())
            .unwrap_or_else(|| "(none)".into());
        let body = decode_one(&m.channel.message_encoding, &schema, &m.data).map_err(|reason| {
            LogError::Decode {
                path: path.to_path_buf(),
                index,
                topic: m.channel.topic.clone(),
                schema: schema.clone(),
                log_time_ns: m.log_time,
                reason,
            }
        })?;
        out.push(LogMessage {
            topic: m.channel.topic.clone(),
            log_time_ns: m.log_time,
            publish_time_ns: m.publish_time,
            schema,
            body,
        });
    }
    Ok(out)
}

/// Decodes every message of the log at `path`, in file order, into its canonical text.
///
/// Protobuf messages are decoded with prost into the foxglove schema type their schema names
/// and must re-encode to exactly the bytes read: prost skips unknown fields silently, and this
/// check turns such a message (or any non-canonical encoding) into an error instead. JSON
/// messages must parse, and those on `tabletop.Expectation` must have exactly its fields.
/// A schema this reader does not know, an unreadable file, a failed chunk CRC or a truncated
/// file is an error that names the file (and the message, by index, topic and time).
pub fn decode_all(path: &Path) -> Result<Vec<DecodedMessage>, LogError> {
    Ok(read_messages(path)?
        .into_iter()
        .map(|m| DecodedMessage {
            text: m.body.canonical_text(),
            topic: m.topic,
            log_time_ns: m.log_time_ns,
            publish_time_ns: m.publish_time_ns,
            schema: m.schema,
        })
        .collect())
}

/// One message's body, from its channel's message encoding and schema name.
pub(crate) fn decode_one(encoding: &str, schema: &str, data: &[u8]) -> Result<Body, String> {
    match encoding {
        "protobuf" => match schema {
            "foxglove.SceneUpdate" => protobuf(data).map(Body::SceneUpdate),
            "foxglove.PosesInFrame" => protobuf(data).map(Body::PosesInFrame),
            "foxglove.FrameTransforms" => protobuf(data).map(Body::FrameTransforms),
            "foxglove.Log" => protobuf(data).map(Body::Log),
            other => Err(format!("no protobuf decoder for schema `{other}`")),
        },
        "json" => {
            let value: Value = serde_json::from_slice(data).map_err(|e| e.to_string())?;
            if schema == EXPECTATION_SCHEMA {
                expectation(&value)?;
            }
            Ok(Body::Json(value))
        }
        other => Err(format!("unknown message encoding `{other}`")),
    }
}

/// Decodes an expectation outcome, refusing missing or extra fields.
pub(crate) fn expectation(value: &Value) -> Result<Expectation, String> {
    let obj = value
        .as_object()
        .ok_or_else(|| format!("an expectation must be an object, not {value}"))?;
    if let Some(extra) = obj
        .keys()
        .find(|k| !matches!(k.as_str(), "what" | "passed" | "detail"))
    {
        return Err(format!("an expectation has no field `{extra}`"));
    }
    serde_json::from_value(value.clone()).map_err(|e| e.to_string())
}

fn protobuf<M: prost::Message + Default>(data: &[u8]) -> Result<M, String> {
    let msg = M::decode(data).map_err(|e| e.to_string())?;
    if msg.encode_to_vec() != data {
        return Err(
            "re-encodes to different bytes (unknown fields or a non-canonical encoding)".into(),
        );
    }
    Ok(msg)
}

/// Compact JSON with the keys of every object sorted, so the text does not depend on the
/// order a writer inserted them.
pub(crate) fn canonical_json(value: &Value) -> String {
    fn sorted(v: &Value) -> Value {
        match v {
            Value::Object(map) => {
                let mut entries: Vec<(&String, &Value)> = map.iter().collect();
                entries.sort_by(|a, b| a.0.cmp(b.0));
                Value::Object(
                    entries
                        .into_iter()
                        .map(|(k, v)| (k.clone(), sorted(v)))
                        .collect(),
                )
            }
            Value::Array(items) => Value::Array(items.iter().map(sorted).collect()),
            other => other.clone(),
        }
    }
    sorted(value).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn canonical_json_sorts_keys_at_every_depth() {
        let a = json!({"b": 1, "a": {"y": [ {"q": 1, "p": 2} ], "x": null}});
        assert_eq!(
            canonical_json(&a),
            r#"{"a":{"x":null,"y":[{"p":2,"q":1}]},"b":1}"#
        );
    }

    #[test]
    fn garbage_does_not_decode() {
        // 0xff is an invalid varint start for a tag sequence this short.
        assert!(decode_one("protobuf", "foxglove.Log", &[0xff]).is_err());
        // Field 15 (unknown to foxglove.Log) as a varint: prost would skip it silently.
        assert!(decode_one("protobuf", "foxglove.Log", &[15 << 3, 1]).is_err());
        assert!(decode_one("json", "tabletop.Any", b"{not json").is_err());
        assert!(decode_one("json", EXPECTATION_SCHEMA, br#"{"what":"x","passed":true}"#).is_err());
        assert!(decode_one(
            "json",
            EXPECTATION_SCHEMA,
            br#"{"what":"x","passed":true,"detail":"","more":1}"#
        )
        .is_err());
        assert!(decode_one("protobuf", "foxglove.Grid", &[]).is_err());
        assert!(decode_one("cdr", "foxglove.Log", &[]).is_err());
    }
}
