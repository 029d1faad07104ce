//! `/estimates`: what each sensing action concluded, one message per action, on one channel
//! whose schema covers the three methods (`cones`, `points`, `probe`).

use serde_json::{json, Value};

/// The topic of sensing results.
pub const ESTIMATES_TOPIC: &str = "/estimates";
/// The schema name of a message on [`ESTIMATES_TOPIC`].
pub const ESTIMATE_SCHEMA: &str = "tabletop.Estimate";

/// The JSON schema of an estimate: one branch per `method`, told apart by its `const`.
pub fn estimate_schema() -> Value {
    let point = json!({"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2});
    let index = json!({"type": ["integer", "null"], "minimum": 0});
    let cones = json!({
        "description": "Every pose consistent with the cone views (Jia & Erdmann §2.2.4, Algorithm 2).",
        "properties": {
            "method": {"const": "cones"},
            "part": {"type": "string"},
            "count": {"type": "integer", "minimum": 0, "description": "Candidate poses."},
            "true_pose_index": {"type": ["integer", "null"], "minimum": 0, "description": "The candidate that holds the true pose, or null."},
            "poses": {
                "type": "array",
                "items": {
                    "type": "object",
                    "properties": {
                        "x": {"type": "number"},
                        "y": {"type": "number"},
                        "theta": {"type": "number"},
                        "residual": {"type": ["number", "null"], "description": "How far the pose is from meeting every cone exactly."}
                    },
                    "required": ["x", "y", "theta", "residual"],
                    "additionalProperties": false
                }
            }
        },
        "required": ["method", "part", "count", "true_pose_index", "poses"],
        "additionalProperties": false
    });
    let points = json!({
        "description": "The corner stable pose named by point detectors (Jia & Erdmann §3).",
        "properties": {
            "method": {"const": "points"},
            "part": {"type": "string"},
            "detectors": {"type": "integer", "minimum": 0, "description": "Sample points read."},
            "poses": {"type": "integer", "minimum": 0, "description": "Analytic poses told apart."},
            "identified": {"type": ["integer", "null"], "minimum": 0, "description": "Index of the pose the readings name, or null."},
            "resting_pose": index
        },
        "required": ["method", "part", "detectors", "poses", "identified", "resting_pose"],
        "additionalProperties": false
    });
    let probe = json!({
        "description": "A proximity-probe reconstruction (Adler et al., Algorithm 1); `error` is null when it succeeded.",
        "properties": {
            "method": {"const": "probe"},
            "part": {"type": "string"},
            "probe": {"type": "string"},
            "count": {"type": "integer", "minimum": 0, "description": "Probes made."},
            "bound": {"type": "number", "description": "3.5n + k + 2."},
            "acute": {"type": "integer", "minimum": 0, "description": "k, acute angles of the reconstruction."},
            "phase1_probes": {"type": "integer", "minimum": 0},
            "vertices": {"type": "array", "items": point},
            "max_vertex_error": {"type": "number", "description": "Largest distance between a true and a reconstructed vertex."},
            "error": {"type": ["string", "null"]}
        },
        "required": ["method", "part", "probe", "count", "bound", "vertices", "error"],
        "additionalProperties": false
    });
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": ESTIMATE_SCHEMA,
        "description": "What a sensing action concluded about a part.",
        "type": "object",
        "oneOf": [cones, points, probe],
        "required": ["method", "part"]
    })
}

impl super::super::run::Runner<'_> {
    /// Writes one estimate on [`ESTIMATES_TOPIC`] under its schema.
    pub(in crate::scenario) fn log_estimate(
        &mut self,
        t: f64,
        value: &Value,
    ) -> Result<(), crate::log::LogError> {
        self.log
            .register_json(ESTIMATES_TOPIC, ESTIMATE_SCHEMA, &estimate_schema())?;
        self.log.json(ESTIMATES_TOPIC, t, value)
    }
}
