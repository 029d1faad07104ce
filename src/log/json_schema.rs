//! JSON-schema channels: the schemas of tabletop's own topics (readings and decisions that have
//! no Foxglove well-known schema) and the expectation record every run writes.

use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

/// The topic of expectation outcomes.
pub const EXPECTATIONS_TOPIC: &str = "/expectations";
/// The schema name of an expectation outcome on [`EXPECTATIONS_TOPIC`].
pub const EXPECTATION_SCHEMA: &str = "tabletop.Expectation";
/// The schema name given to a JSON topic written without [`register_json`](super::LogWriter::register_json).
pub const ANY_SCHEMA: &str = "tabletop.Any";

/// One expectation's outcome, as written on `/expectations` and as `tabletop run` and
/// `tabletop inspect` report it (DESIGN.md: `expectations: [{what, passed, detail}]`).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Expectation {
    /// What was expected, in words ("square rests against fences x0 and y0").
    pub what: String,
    /// Whether it held.
    pub passed: bool,
    /// The measured values behind the verdict.
    pub detail: String,
}

/// The JSON schema of [`Expectation`].
pub fn expectation_schema() -> Value {
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": EXPECTATION_SCHEMA,
        "description": "The outcome of one expectation of a tabletop scenario.",
        "type": "object",
        "properties": {
            "what": {"type": "string", "description": "What was expected."},
            "passed": {"type": "boolean", "description": "Whether it held."},
            "detail": {"type": "string", "description": "The measured values behind the verdict."}
        },
        "required": ["what", "passed", "detail"],
        "additionalProperties": false
    })
}

/// The schema of a JSON topic nobody registered: any JSON value.
pub fn any_schema() -> Value {
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": ANY_SCHEMA,
        "description": "Any JSON value (the topic was written without a registered schema)."
    })
}
