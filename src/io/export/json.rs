//! The JSON format: models keyed by name, matrices as arrays of rows.

use super::check_models;
use crate::analysis::outputs::StateSpace;
use crate::error::{Error, Result};
use nalgebra::DMatrix;
use serde_json::{json, Value};

fn json_matrix(m: &DMatrix<f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|i| {
                Value::Array(
                    (0..m.ncols())
                        .map(|j| {
                            serde_json::Number::from_f64(m[(i, j)])
                                .map(Value::Number)
                                .unwrap_or(Value::Null)
                        })
                        .collect(),
                )
            })
            .collect(),
    )
}

/// JSON: `{"NAME": {"states", "state_units", "inputs", "input_units",
/// "outputs", "output_units", "A", "B", "C", "D"}, ...}` (models keyed by
/// name, in serde_json's key order), matrices as arrays of rows; numbers
/// round-trip exactly (non-finite ones are `null`).
pub fn to_json(models: &[(&str, &StateSpace)]) -> Result<String> {
    check_models(models)?;
    let mut map = serde_json::Map::new();
    for (name, ss) in models {
        map.insert(
            name.to_string(),
            json!({
                "states": ss.states,
                "state_units": ss.state_units,
                "inputs": ss.inputs,
                "input_units": ss.input_units,
                "outputs": ss.outputs,
                "output_units": ss.output_units,
                "A": json_matrix(&ss.a),
                "B": json_matrix(&ss.b),
                "C": json_matrix(&ss.c),
                "D": json_matrix(&ss.d),
            }),
        );
    }
    serde_json::to_string_pretty(&Value::Object(map)).map_err(|e| Error::InvalidParameter {
        field: "json".into(),
        reason: e.to_string(),
    })
}
