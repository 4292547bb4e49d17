//! Observers of a racing run: the MPC's predicted horizons for figures, each step's QP written
//! to a folder, and each step's wall time (machine measurements, kept out of the record).

use crate::control::mpc::RacingMpc;
use crate::control::Command;
use crate::plant::Measurement;
use crate::sim::Observer;
use std::path::PathBuf;

/// One predicted horizon is kept every this many MPC steps (1 s at 15 Hz).
pub const HORIZON_EVERY: usize = 15;

/// What a racing run's observer collected.
#[derive(Clone, Debug, Default)]
pub struct RacingCapture {
    /// Predicted horizons (x, y), one every [`HORIZON_EVERY`] steps.
    pub horizons: Vec<Vec<(f64, f64)>>,
    /// Wall time of every MPC step, ms.
    pub step_ms: Vec<f64>,
    /// Where each step's QP is written (`qp-00000.json`, ...; the format is documented on
    /// [`crate::control::mpc::qp::QpExport`]), with Clarabel's own file of the same QP beside
    /// it (`qp-00000.clarabel.json`, `DefaultSolver::load_from_file` reads it), when asked.
    pub dump_dir: Option<PathBuf>,
    /// QP files that could not be written.
    pub dump_errors: usize,
    steps: usize,
}

impl RacingCapture {
    /// A capture that also writes each step's QP into `dump_dir` when given.
    pub fn new(dump_dir: Option<PathBuf>) -> RacingCapture {
        RacingCapture {
            dump_dir,
            ..RacingCapture::default()
        }
    }
}

impl Observer<RacingMpc> for RacingCapture {
    fn on_outer_tick(&mut self, _m: &Measurement, _cmd: &Command, mpc: &RacingMpc) {
        if let (Some(dir), Some(qp)) = (&self.dump_dir, mpc.export_qp()) {
            let path = dir.join(format!("qp-{:05}.json", self.steps));
            if qp.write_json(&path).is_err() {
                self.dump_errors += 1;
            }
            // Beside it, the same QP in Clarabel's own file format (load_from_file reads it).
            let native = dir.join(format!("qp-{:05}.clarabel.json", self.steps));
            if mpc.save_qp_clarabel(&native).is_err() {
                self.dump_errors += 1;
            }
        }
        if self.steps.is_multiple_of(HORIZON_EVERY) {
            self.horizons.push(mpc.predicted_path());
        }
        self.step_ms.push(1e3 * mpc.stats().last_tick_s);
        self.steps += 1;
    }
}
