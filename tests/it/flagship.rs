//! The flagship scenario's log opens with every topic decoded: it is run with the binary, as
//! README's first command runs it, and its MCAP file is read back with the `mcap` crate's reader
//! (never through `tabletop::log`). Every channel must have a schema that describes its
//! messages:
//!
//! - a protobuf channel's schema is a `FileDescriptorSet` that defines the message it names;
//!   every message is walked field by field against that descriptor (each field number declared,
//!   with a wire type its declared type allows, nested messages recursively, strings UTF-8), and
//!   decoded with prost into the foxglove type of the same name, consuming every byte;
//! - a JSON channel's schema is a JSON schema other than the permissive `tabletop.Any`; every
//!   message parses as JSON and is validated against it by [`validate`], which knows the
//!   keywords the schemas use and refuses any other, so no constraint is silently skipped.

use super::{assert_exit, json_of, root, scratch, tabletop};
use foxglove::messages as fg;
use foxglove::prost_types::field_descriptor_proto::{Label, Type};
use foxglove::prost_types::{DescriptorProto, FileDescriptorSet};
use prost::Message as _;
use serde_json::{json, Value};
use std::collections::BTreeMap;

/// Validates `v` against the JSON schema `s` (the subset of draft 2020-12 that tabletop's
/// schemas use: `type`, `properties`, `required`, `additionalProperties`, `items`, `minItems`,
/// `maxItems`, `minimum`, `maximum`, `const`, `enum`, `oneOf`, and the annotations `$schema`,
/// `title`, `description`). A keyword outside that subset is an error, not a pass.
fn validate(v: &Value, s: &Value, at: &str) -> Result<(), String> {
    let s = match s {
        Value::Bool(true) => return Ok(()),
        Value::Object(m) => m,
        other => return Err(format!("{at}: schema {other} is not an object")),
    };
    for (k, rule) in s {
        match k.as_str() {
            "$schema" | "title" | "description" => {}
            "type" => {
                let names: Vec<&str> = match rule {
                    Value::String(t) => vec![t.as_str()],
                    Value::Array(ts) => ts.iter().filter_map(Value::as_str).collect(),
                    _ => return Err(format!("{at}: bad `type` {rule}")),
                };
                if !names.iter().any(|t| has_type(v, t)) {
                    return Err(format!("{at}: {v} is not of type {rule}"));
                }
            }
            "properties" => {
                if let (Some(obj), Some(props)) = (v.as_object(), rule.as_object()) {
                    for (name, sub) in props {
                        if let Some(x) = obj.get(name) {
                            validate(x, sub, &format!("{at}.{name}"))?;
                        }
                    }
                }
            }
            "required" => {
                if let Some(obj) = v.as_object() {
                    for name in rule.as_array().into_iter().flatten() {
                        let name = name.as_str().unwrap_or_default();
                        if !obj.contains_key(name) {
                            return Err(format!("{at}: required key `{name}` is missing"));
                        }
                    }
                }
            }
            "additionalProperties" => {
                if let Some(obj) = v.as_object() {
                    let declared = s.get("properties").and_then(Value::as_object);
                    for (name, x) in obj {
                        if declared.is_some_and(|d| d.contains_key(name)) {
                            continue;
                        }
                        match rule {
                            Value::Bool(false) => {
                                return Err(format!("{at}: key `{name}` is not in the schema"))
                            }
                            sub => validate(x, sub, &format!("{at}.{name}"))?,
                        }
                    }
                }
            }
            "items" => {
                for (i, x) in v.as_array().into_iter().flatten().enumerate() {
                    validate(x, rule, &format!("{at}[{i}]"))?;
                }
            }
            "minItems" | "maxItems" => {
                if let (Some(a), Some(n)) = (v.as_array(), rule.as_u64()) {
                    let ok = if k == "minItems" {
                        a.len() as u64 >= n
                    } else {
                        a.len() as u64 <= n
                    };
                    if !ok {
                        return Err(format!("{at}: {} items breaks {k} {n}", a.len()));
                    }
                }
            }
            "minimum" | "maximum" => {
                if let (Some(x), Some(b)) = (v.as_f64(), rule.as_f64()) {
                    if (k == "minimum" && x < b) || (k == "maximum" && x > b) {
                        return Err(format!("{at}: {x} breaks {k} {b}"));
                    }
                }
            }
            "const" => {
                if v != rule {
                    return Err(format!("{at}: {v} is not {rule}"));
                }
            }
            "enum" => {
                if !rule.as_array().is_some_and(|e| e.contains(v)) {
                    return Err(format!("{at}: {v} is not one of {rule}"));
                }
            }
            "oneOf" => {
                let branches = rule.as_array().cloned().unwrap_or_default();
                let errs: Vec<String> = branches
                    .iter()
                    .filter_map(|b| validate(v, b, at).err())
                    .collect();
                if branches.len() - errs.len() != 1 {
                    return Err(format!(
                        "{at}: {} of {} `oneOf` branches hold ({})",
                        branches.len() - errs.len(),
                        branches.len(),
                        errs.join("; ")
                    ));
                }
            }
            other => return Err(format!("{at}: keyword `{other}` is not understood")),
        }
    }
    Ok(())
}

fn has_type(v: &Value, t: &str) -> bool {
    match t {
        "object" => v.is_object(),
        "array" => v.is_array(),
        "string" => v.is_string(),
        "boolean" => v.is_boolean(),
        "null" => v.is_null(),
        "number" => v.is_number(),
        "integer" => v.is_i64() || v.is_u64(),
        _ => false,
    }
}

/// Every message type a descriptor set defines, by its full name (`.foxglove.SceneUpdate`).
fn message_types(fds: &FileDescriptorSet) -> BTreeMap<String, DescriptorProto> {
    fn add(prefix: &str, msgs: &[DescriptorProto], out: &mut BTreeMap<String, DescriptorProto>) {
        for m in msgs {
            let name = format!("{prefix}.{}", m.name());
            add(&name, &m.nested_type, out);
            out.insert(name, m.clone());
        }
    }
    let mut out = BTreeMap::new();
    for f in &fds.file {
        let prefix = if f.package().is_empty() {
            String::new()
        } else {
            format!(".{}", f.package())
        };
        add(&prefix, &f.message_type, &mut out);
    }
    out
}

/// A base-128 varint at `buf[*i..]`.
fn varint(buf: &[u8], i: &mut usize) -> Result<u64, String> {
    let mut v = 0u64;
    for shift in (0..64).step_by(7) {
        let b = *buf.get(*i).ok_or("varint runs past the end")?;
        *i += 1;
        v |= u64::from(b & 0x7f) << shift;
        if b & 0x80 == 0 {
            return Ok(v);
        }
    }
    Err("varint longer than 10 bytes".into())
}

/// Walks one protobuf message against its descriptor: every field is declared, its wire type
/// fits its declared type, strings are UTF-8 and nested messages are walked in turn.
fn walk(
    buf: &[u8],
    ty: &DescriptorProto,
    types: &BTreeMap<String, DescriptorProto>,
    at: &str,
) -> Result<(), String> {
    let mut i = 0;
    while i < buf.len() {
        let tag = varint(buf, &mut i)?;
        let (number, wire) = ((tag >> 3) as i32, tag & 7);
        let field = ty
            .field
            .iter()
            .find(|f| f.number() == number)
            .ok_or_else(|| format!("{at}: field number {number} is not in `{}`", ty.name()))?;
        let here = format!("{at}.{}", field.name());
        let t = field.r#type();
        let scalar_wire = match t {
            Type::Double | Type::Fixed64 | Type::Sfixed64 => 1,
            Type::Float | Type::Fixed32 | Type::Sfixed32 => 5,
            Type::String | Type::Bytes | Type::Message | Type::Group => 2,
            _ => 0,
        };
        let packed = field.label() == Label::Repeated && scalar_wire != 2 && wire == 2;
        if wire != scalar_wire && !packed {
            return Err(format!("{here}: wire type {wire} for a {t:?} field"));
        }
        match wire {
            0 => {
                varint(buf, &mut i)?;
            }
            1 => i += 8,
            5 => i += 4,
            2 => {
                let n = varint(buf, &mut i)? as usize;
                let body = buf
                    .get(i..i + n)
                    .ok_or_else(|| format!("{here}: {n} bytes run past the end"))?;
                i += n;
                match t {
                    Type::String => {
                        std::str::from_utf8(body).map_err(|e| format!("{here}: {e}"))?;
                    }
                    Type::Message => {
                        let sub = types.get(field.type_name()).ok_or_else(|| {
                            format!("{here}: type `{}` is not defined", field.type_name())
                        })?;
                        walk(body, sub, types, &here)?;
                    }
                    _ => {}
                }
            }
            w => return Err(format!("{here}: wire type {w} is not supported")),
        }
        if i > buf.len() {
            return Err(format!("{here}: the field runs past the end"));
        }
    }
    Ok(())
}

/// Decodes a protobuf message with prost into the foxglove type its schema names; `Err` for a
/// schema name with no such type or bytes that do not decode.
fn decode_foxglove(schema: &str, data: &[u8]) -> Result<(), String> {
    let r = match schema {
        "foxglove.SceneUpdate" => fg::SceneUpdate::decode(data).map(|_| ()),
        "foxglove.PosesInFrame" => fg::PosesInFrame::decode(data).map(|_| ()),
        "foxglove.FrameTransforms" => fg::FrameTransforms::decode(data).map(|_| ()),
        "foxglove.Log" => fg::Log::decode(data).map(|_| ()),
        other => return Err(format!("no foxglove type for schema `{other}`")),
    };
    r.map_err(|e| e.to_string())
}

/// What one channel of a log holds, once every message of it decoded.
#[derive(Debug)]
struct Decoded {
    schema: String,
    messages: usize,
    json: Vec<Value>,
}

/// Reads a log and decodes every message of every channel with its schema; `Err` names the
/// first channel or message that has no usable schema or does not decode.
fn decode_every_channel(bytes: &[u8]) -> Result<BTreeMap<String, Decoded>, String> {
    let summary = mcap::Summary::read(bytes)
        .map_err(|e| e.to_string())?
        .ok_or("no summary section")?;
    let mut out = BTreeMap::new();
    let mut descriptors = BTreeMap::new();
    for c in summary.channels.values() {
        let s = c
            .schema
            .as_ref()
            .ok_or_else(|| format!("channel `{}` has no schema", c.topic))?;
        match (s.encoding.as_str(), c.message_encoding.as_str()) {
            ("protobuf", "protobuf") => {
                let fds = FileDescriptorSet::decode(&s.data[..])
                    .map_err(|e| format!("`{}`: schema data: {e}", c.topic))?;
                let types = message_types(&fds);
                if !types.contains_key(&format!(".{}", s.name)) {
                    return Err(format!(
                        "`{}`: schema does not define `{}`",
                        c.topic, s.name
                    ));
                }
                descriptors.insert(c.topic.clone(), types);
            }
            ("jsonschema", "json") => {
                if s.name == "tabletop.Any" {
                    return Err(format!(
                        "`{}` has only the permissive schema tabletop.Any",
                        c.topic
                    ));
                }
                let schema: Value = serde_json::from_slice(&s.data)
                    .map_err(|e| format!("`{}`: schema data: {e}", c.topic))?;
                if schema.get("required").is_none() {
                    return Err(format!(
                        "`{}`: schema `{}` requires no key",
                        c.topic, s.name
                    ));
                }
            }
            (se, me) => {
                return Err(format!(
                    "`{}`: schema encoding `{se}` with message encoding `{me}`",
                    c.topic
                ))
            }
        }
        out.insert(
            c.topic.clone(),
            Decoded {
                schema: s.name.clone(),
                messages: 0,
                json: Vec::new(),
            },
        );
    }
    for m in mcap::MessageStream::new(bytes).map_err(|e| e.to_string())? {
        let m = m.map_err(|e| e.to_string())?;
        let topic = &m.channel.topic;
        let s = m.channel.schema.as_ref().expect("checked above");
        let at = format!("{topic} message at {} ns", m.log_time);
        let d = out
            .get_mut(topic)
            .ok_or_else(|| format!("{at}: its channel is not in the summary"))?;
        if s.encoding == "protobuf" {
            let types = &descriptors[topic];
            walk(&m.data, &types[&format!(".{}", s.name)], types, &at)?;
            decode_foxglove(&s.name, &m.data).map_err(|e| format!("{at}: {e}"))?;
        } else {
            let v: Value =
                serde_json::from_slice(&m.data).map_err(|e| format!("{at}: not JSON: {e}"))?;
            let schema: Value = serde_json::from_slice(&s.data).expect("checked above");
            validate(&v, &schema, &at)?;
            d.json.push(v);
        }
        d.messages += 1;
    }
    Ok(out)
}

#[test]
fn the_flagship_log_decodes_on_every_channel_with_its_schema() {
    let dir = scratch("flagship");
    let out = tabletop(&[
        "run",
        "scenarios/flagship.toml",
        "--log-dir",
        dir.to_str().unwrap(),
        "--json",
    ]);
    assert_exit(&out, 0);
    let doc = json_of(&out);
    let log = root().join(doc["scenarios"][0]["log"].as_str().unwrap());
    let bytes = std::fs::read(&log).unwrap();
    let channels = decode_every_channel(&bytes).unwrap_or_else(|e| panic!("{e}"));

    // Every stage is on its own topics, and no channel is empty.
    for topic in [
        "/scene",
        "/tf",
        "/poses",
        "/events",
        "/expectations",
        "/checkpoints",
        "/settle",
        "/sensors/detectors",
        "/detectors",
        "/sensors/cones",
        "/estimates",
        "/probes",
        "/cage",
    ] {
        assert!(channels.contains_key(topic), "no `{topic}` in the log");
    }
    for (topic, d) in &channels {
        assert!(d.messages > 0, "`{topic}` ({}) has no message", d.schema);
    }
    let scene = &channels["/scene"];
    assert_eq!(scene.schema, "foxglove.SceneUpdate");

    // The stages in their order, each with all its expectations held; the three sensing
    // methods each concluded once; every expectation passed.
    let stages: Vec<(&str, u64, u64)> = channels["/checkpoints"]
        .json
        .iter()
        .map(|c| {
            (
                c["checkpoint"].as_str().unwrap(),
                c["expectations"].as_u64().unwrap(),
                c["held"].as_u64().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        stages,
        vec![("fed", 1, 1), ("settled", 3, 3), ("measured", 1, 1)]
    );
    let methods: Vec<&str> = channels["/estimates"]
        .json
        .iter()
        .map(|e| e["method"].as_str().unwrap())
        .collect();
    assert_eq!(methods, vec!["points", "cones", "probe"]);
    let expectations = &channels["/expectations"].json;
    assert_eq!(
        expectations.len(),
        doc["scenarios"][0]["expectations"]
            .as_array()
            .unwrap()
            .len()
    );
    for e in expectations {
        assert_eq!(e["passed"], json!(true), "{e}");
    }
}

#[test]
fn the_decoder_rejects_what_the_schemas_do_not_describe() {
    // The JSON validator: a missing required key, a wrong type, an undeclared key, an item
    // count, a const, a oneOf that no branch or two branches meet, an unknown keyword.
    let s = json!({"type": "object", "properties": {"a": {"type": "integer", "minimum": 0},
        "p": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2}},
        "required": ["a"], "additionalProperties": false});
    assert!(validate(&json!({"a": 1, "p": [1.0, 2.0]}), &s, "m").is_ok());
    assert!(validate(&json!({"p": [1.0, 2.0]}), &s, "m")
        .unwrap_err()
        .contains("`a` is missing"));
    assert!(validate(&json!({"a": 1.5}), &s, "m").is_err());
    assert!(validate(&json!({"a": -1}), &s, "m").is_err());
    assert!(validate(&json!({"a": 1, "b": 2}), &s, "m")
        .unwrap_err()
        .contains("`b`"));
    assert!(validate(&json!({"a": 1, "p": [1.0]}), &s, "m").is_err());
    assert!(validate(&json!({"a": 1, "p": [1.0, "x"]}), &s, "m").is_err());
    let one = json!({"oneOf": [{"properties": {"m": {"const": "x"}}, "required": ["m"]},
        {"properties": {"m": {"const": "y"}}, "required": ["m"]}]});
    assert!(validate(&json!({"m": "x"}), &one, "m").is_ok());
    assert!(validate(&json!({"m": "z"}), &one, "m").is_err());
    let both = json!({"oneOf": [{"required": ["m"]}, {"type": "object"}]});
    assert!(validate(&json!({"m": 1}), &both, "m").is_err());
    assert!(validate(&json!(1), &json!({"pattern": "x"}), "m")
        .unwrap_err()
        .contains("not understood"));

    // The protobuf walk: a foxglove.Log message with an extra field number 99 that its
    // descriptor does not declare, and one whose `message` field is cut short.
    let log = fg::Log {
        message: "hello".into(),
        name: "n".into(),
        ..Default::default()
    };
    let fds = FileDescriptorSet::decode(
        &<fg::Log as foxglove::Encode>::get_schema()
            .expect("foxglove.Log has a schema")
            .data[..],
    )
    .unwrap();
    let types = message_types(&fds);
    let ty = &types[".foxglove.Log"];
    let good = log.encode_to_vec();
    assert!(walk(&good, ty, &types, "log").is_ok());
    let mut extra = good.clone();
    extra.extend_from_slice(&[(99 << 3) as u8 | 0x80, 0x06, 0x01]);
    assert!(walk(&extra, ty, &types, "log")
        .unwrap_err()
        .contains("field number 99"));
    assert!(walk(&good[..good.len() - 1], ty, &types, "log").is_err());
}
