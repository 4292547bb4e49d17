//! The H-infinity weights file (`scenes/weights/*.ron`): parsing and located validation errors.

use super::error::{outer_position, SceneError};
use super::load::load_ron;
use super::scene_file::locate_item_field;
use crate::control::{Weight, Weights};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The file form of [`Weights`]: RON lists `[..]` (a fixed-size array would be a RON tuple).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Weights")]
struct WeightsFile {
    w1: Vec<Weight>,
    w2: Vec<Weight>,
    w3: Vec<Weight>,
}

/// Loads and validates a weights file; errors name the file, line:column and field.
pub fn load_weights(path: &Path) -> Result<Weights, SceneError> {
    let loaded = load_ron::<WeightsFile>(path)?;
    let f = &loaded.value;
    let mut lists = Vec::with_capacity(3);
    for (name, list) in [("w1", &f.w1), ("w2", &f.w2), ("w3", &f.w3)] {
        match <[Weight; 2]>::try_from(list.as_slice()) {
            Ok(pair) => lists.push(pair),
            Err(_) => {
                return Err(SceneError::field(
                    path,
                    &loaded.source,
                    name,
                    format!(
                        "expected two weights [v channel, omega channel], got {}",
                        list.len()
                    ),
                ))
            }
        }
    }
    let weights = Weights {
        w1: lists[0],
        w2: lists[1],
        w3: lists[2],
    };
    if let Some((field, reason)) = weights.validate().into_iter().next() {
        // field is like w1[0].crossover or w2[1].
        let (head, sub) = field.split_once('.').unwrap_or((field.as_str(), ""));
        let (list, idx) = head.split_once('[').unwrap_or((head, "0]"));
        let idx: usize = idx.trim_end_matches(']').parse().unwrap_or(0);
        // A constant has no named field: point at the item itself (the name never matches a key).
        let sub = if sub.is_empty() { "Constant" } else { sub };
        let pos = locate_item_field(&loaded.source, list, idx, sub)
            .unwrap_or_else(|| outer_position(&loaded.source));
        return Err(SceneError::at(path, pos, Some(field.clone()), reason));
    }
    Ok(weights)
}
