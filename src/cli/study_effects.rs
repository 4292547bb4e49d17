//! `diffdrive study effects [--plant ...] [--out DIR]`: the robustness of each c.g. position to
//! the real-robot effects, as a table, JSON and a figure.

use super::study::{bundled_root, create_dir, finish};
use super::{CliError, PlantChoice};
use crate::plant::PlantKind;
use crate::report::effects_report::{effects_figure, summary_json, table_text};
use crate::study::effects::{run_count, run_effects_study};
use std::path::PathBuf;

/// Runs the effects study on `plants` (default physics and lpv) into `out`.
pub fn effects(
    plant: Option<PlantChoice>,
    out: Option<PathBuf>,
    scenes: Option<PathBuf>,
    json: bool,
) -> Result<(), CliError> {
    let plants = match plant {
        None => vec![PlantKind::Physics, PlantKind::Lpv],
        s => PlantChoice::resolve(s, PlantKind::Physics),
    };
    let out = out.unwrap_or_else(|| PathBuf::from("out/study-effects"));
    let root = scenes.unwrap_or_else(bundled_root);
    let pb = super::runs_bar(run_count(&plants), "effects study", json);
    let study = run_effects_study(&root, &plants, || pb.inc(1))?;
    pb.finish_and_clear();
    create_dir(&out)?;
    let mut text = String::new();
    for &p in &plants {
        text.push_str(&table_text(&study, p));
        effects_figure(&study, p, &out)?;
    }
    finish(&out, "effects", &summary_json(&study), &text, json)
}
