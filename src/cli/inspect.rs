//! `tabletop inspect LOG`: what a log holds — topics, schemas, message counts, time span,
//! header, expectation outcomes — read with the `mcap` crate's reader.

use super::{CliError, Globals, Outcome};
use crate::log::{decode_all, nanos_to_seconds, summarize, DecodedMessage, LogSummary};
use clap::Args;
use serde_json::json;
use std::fmt::Write as _;

/// Summarise an MCAP log written by `tabletop run`.
#[derive(Debug, Args)]
#[command(after_long_help = "\
What it shows: every topic with its schema and message count, the time span in simulation \
seconds (log times are simulation times, starting at 0), the writer named in the header, and \
the outcome of each expectation recorded on /expectations.

The log is read completely: chunk checksums are verified and the statistics in the summary are \
checked against the messages. A missing, truncated or corrupt file exits 2 and names the file.

Topics of a tabletop log:
  /scene         foxglove.SceneUpdate      parts, fences, robots, sensor rays
  /poses         foxglove.PosesInFrame     part poses in the world frame
  /tf            foxglove.FrameTransforms  one frame per part, child of `world`
  /events        foxglove.Log              timeline steps and verdicts
  /expectations  tabletop.Expectation      {what, passed, detail} (JSON)
  /sensors/..., /estimates, /cage, /settle readings and decisions (JSON)

To look at a log, open it in Foxglove (app.foxglove.dev or the desktop app) or Lichtblick: \
File > Open local file, then add a 3D panel (top-down view) and a Log panel for /events.

--messages decodes every message as the regression suite does (any message that does not decode \
is an error, exit 2) and prints it with its log time; --topic keeps one topic.

Examples:
  tabletop inspect logs/corner_drop.mcap
  tabletop inspect logs/corner_drop.mcap --json | jq '.expectations[] | select(.passed | not)'
  tabletop inspect logs/corner_drop.mcap --messages --topic /events")]
pub struct InspectArgs {
    /// The MCAP log (for example logs/<scenario>.mcap).
    #[arg(value_name = "LOG")]
    pub log: std::path::PathBuf,
    /// Also decode and print every message (protobuf through the foxglove schema types, JSON
    /// with sorted keys), one a line; with --json, under `decoded`.
    #[arg(long)]
    pub messages: bool,
    /// With --messages, only the messages on this topic (repeat for several).
    #[arg(long, value_name = "TOPIC", requires = "messages")]
    pub topic: Vec<String>,
}

pub fn run(a: &InspectArgs, _g: &Globals) -> Result<Outcome, CliError> {
    let s = summarize(&a.log).map_err(|e| CliError::Input(e.to_string()))?;
    let mut doc = document(&s);
    let mut text = text(&s);
    if a.messages {
        if let Some(t) = a
            .topic
            .iter()
            .find(|t| !s.topics.iter().any(|k| &k.name == *t))
        {
            let known: Vec<&str> = s.topics.iter().map(|k| k.name.as_str()).collect();
            return Err(CliError::Input(format!(
                "--topic {t}: {} has no such topic (it has {})",
                a.log.display(),
                known.join(", ")
            )));
        }
        let decoded: Vec<DecodedMessage> = decode_all(&a.log)
            .map_err(|e| CliError::Input(e.to_string()))?
            .into_iter()
            .filter(|m| a.topic.is_empty() || a.topic.contains(&m.topic))
            .collect();
        text.push('\n');
        for m in &decoded {
            let _ = writeln!(
                text,
                "{:>14.9}  {}  {}",
                nanos_to_seconds(m.log_time_ns),
                m.topic,
                m.text
            );
        }
        doc["decoded"] = decoded
            .iter()
            .map(|m| {
                json!({
                    "topic": m.topic,
                    "log_time": nanos_to_seconds(m.log_time_ns),
                    "log_time_ns": m.log_time_ns,
                    "schema": m.schema,
                    "text": m.text,
                })
            })
            .collect();
    }
    Ok(Outcome::ok(doc, text))
}

/// The JSON document (DESIGN.md: `topics: [{name, schema, messages}]`, `start`, `end`).
fn document(s: &LogSummary) -> serde_json::Value {
    json!({
        "path": s.path.display().to_string(),
        "library": s.library,
        "profile": s.profile,
        "topics": s.topics.iter().map(|t| json!({
            "name": t.name,
            "schema": t.schema,
            "schema_encoding": t.schema_encoding,
            "message_encoding": t.message_encoding,
            "messages": t.messages,
        })).collect::<Vec<_>>(),
        "start": s.start,
        "end": s.end,
        "messages": s.messages,
        "chunks": s.chunks,
        "expectations": s.expectations.iter().map(|e| json!({
            "what": e.what,
            "passed": e.passed,
            "detail": e.detail,
        })).collect::<Vec<_>>(),
        "passed": s.passed(),
    })
}

fn text(s: &LogSummary) -> String {
    let mut out = String::new();
    let span = match (s.start, s.end) {
        (Some(a), Some(b)) => format!("{a:.3} s to {b:.3} s ({:.3} s)", b - a),
        _ => "no messages".to_string(),
    };
    let _ = writeln!(out, "{}", s.path.display());
    let _ = writeln!(out, "  written by  {}", s.library);
    let _ = writeln!(out, "  time span   {span}");
    let _ = writeln!(
        out,
        "  messages    {} on {} topic{}, {} chunk{}\n",
        s.messages,
        s.topics.len(),
        plural(s.topics.len() as u64),
        s.chunks,
        plural(u64::from(s.chunks))
    );
    let rows: Vec<[String; 4]> = s
        .topics
        .iter()
        .map(|t| {
            [
                t.name.clone(),
                t.schema.clone(),
                t.message_encoding.clone(),
                t.messages.to_string(),
            ]
        })
        .collect();
    let head = ["topic", "schema", "encoding", "messages"].map(String::from);
    let mut widths = head.clone().map(|h| h.chars().count());
    for r in &rows {
        for (w, c) in widths.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    for r in std::iter::once(&head).chain(&rows) {
        let _ = writeln!(
            out,
            "  {:<w0$}  {:<w1$}  {:<w2$}  {:>w3$}",
            r[0],
            r[1],
            r[2],
            r[3],
            w0 = widths[0],
            w1 = widths[1],
            w2 = widths[2],
            w3 = widths[3]
        );
    }
    if s.expectations.is_empty() {
        let _ = writeln!(out, "\n  no expectations recorded");
    } else {
        let failed = s.expectations.iter().filter(|e| !e.passed).count();
        let _ = writeln!(
            out,
            "\n  expectations: {} passed, {failed} failed",
            s.expectations.len() - failed
        );
        for e in &s.expectations {
            let mark = if e.passed { "PASS" } else { "FAIL" };
            let _ = writeln!(out, "  {mark}  {}: {}", e.what, e.detail);
        }
    }
    out
}

fn plural(n: u64) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}
