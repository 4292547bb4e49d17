//! `results.jsonl`: one JSON object per finished case, appended as it finishes; and
//! `sweep.json`, the manifest that ties a results folder to its sweep and input files.

use super::spec::SweepSpec;
use super::stability::Stability;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

/// One case's result (one line of `results.jsonl`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    /// The sweep's hash (see [`Manifest::hash`]).
    pub hash: String,
    /// Case index: `sample * plants + plant`.
    pub index: usize,
    /// Sample index.
    pub sample: usize,
    /// Plant name (`lpv`, `nonlinear`, `physics`).
    pub plant: String,
    /// The swept fields' values, by field path.
    pub params: BTreeMap<String, serde_json::Value>,
    /// The outcome's name (`completed`, `timed_out`, `off_track`, ...).
    pub label: String,
    /// How the run ended (the typed outcome: `{"kind": "completed"}`, `{"kind": "diverged",
    /// "t": .., "why": ..}`, ...).
    pub outcome: serde_json::Value,
    /// When saturation and slip first happened, s (`null`: never).
    pub flags: serde_json::Value,
    /// The run's notes.
    pub notes: Vec<String>,
    /// The typed metrics of the run's task, without wall-clock fields (non-finite values are
    /// `null`, counts are integers).
    pub metrics: BTreeMap<String, serde_json::Value>,
    /// The model's stability facts at the case's operating point.
    pub stability: Stability,
    /// Wall-clock measurements (ms, and `case_s` in s); ignored by comparisons.
    pub timings: BTreeMap<String, f64>,
}

impl CaseResult {
    /// A metric or stability key's value (NaN when absent or null): `stability_margin`,
    /// `max_real_pole`, `boundary_speed` (NaN when none), or any metric name.
    pub fn value(&self, key: &str) -> f64 {
        match key {
            "stability_margin" => self.stability.stability_margin,
            "max_real_pole" => self.stability.max_real_pole,
            "boundary_speed" => self.stability.boundary_speed.unwrap_or(f64::NAN),
            k => self
                .metrics
                .get(k)
                .and_then(serde_json::Value::as_f64)
                .unwrap_or(f64::NAN),
        }
    }

    /// The result without its timings (what must be equal between two runs of a case).
    pub fn without_timings(&self) -> CaseResult {
        CaseResult {
            timings: BTreeMap::new(),
            ..self.clone()
        }
    }

    /// One JSON line (with the newline).
    pub fn to_line(&self) -> String {
        let mut s = serde_json::to_string(self).unwrap_or_default();
        s.push('\n');
        s
    }
}

/// The manifest `sweep.json` of a results folder.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// FNV-1a 64-bit hash (hex) of the sweep file and every file the base scene reads (scene,
    /// robots, track): a change in any of them changes it. A change detector, not a
    /// cryptographic digest.
    pub hash: String,
    /// The sweep.
    pub spec: SweepSpec,
    /// Number of cases of the whole sweep.
    pub cases: usize,
    /// The shard `(K, N)` this folder holds, `None` for all cases.
    pub shard: Option<(usize, usize)>,
}

/// FNV-1a, 64 bits, over the given byte strings with their lengths.
pub fn fnv1a(parts: &[&[u8]]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |b: u8| {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    };
    for p in parts {
        for b in (p.len() as u64).to_le_bytes() {
            eat(b);
        }
        for &b in *p {
            eat(b);
        }
    }
    format!("{h:016x}")
}

/// A result with the exact line it was read from (lines are copied, never re-serialised, so
/// merging and sorting keep every number's text).
pub type Line = (CaseResult, String);

/// Longest line of `results.jsonl` read, bytes: a case's result is about 1 KB (its metrics,
/// stability facts, notes and timings), so 64 KiB is far beyond any line the runner writes.
pub const MAX_RESULT_LINE_BYTES: u64 = 64 * 1024;

/// Reads `results.jsonl` of a sweep of `cases` cases, line by line: a line longer than
/// [`MAX_RESULT_LINE_BYTES`], or more result lines than `cases`, is an error, so a file of at
/// most `cases` times the line limit is read and an endless one is refused. A last line
/// without its newline (a run killed while writing) is dropped and cut from the file; any
/// other line that does not parse is an error.
pub fn read_results(path: &Path, cases: usize) -> Result<Vec<Line>, String> {
    use std::io::{BufRead, Read};
    let file = match std::fs::File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(format!("{}: cannot read: {e}", path.display())),
    };
    let mut reader = std::io::BufReader::new(file);
    let mut out = Vec::new();
    let mut complete = 0u64;
    for number in 1.. {
        let mut bytes = Vec::new();
        let got = (&mut reader)
            .take(MAX_RESULT_LINE_BYTES + 1)
            .read_until(b'\n', &mut bytes)
            .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
        if got == 0 {
            break;
        }
        if bytes.last() != Some(&b'\n') {
            if bytes.len() as u64 > MAX_RESULT_LINE_BYTES {
                return Err(format!(
                    "{}:{number}: a line longer than {} KiB, the limit of a case result",
                    path.display(),
                    MAX_RESULT_LINE_BYTES >> 10
                ));
            }
            // The end of the file without a newline: a partial last line.
            std::fs::OpenOptions::new()
                .write(true)
                .open(path)
                .and_then(|f| f.set_len(complete))
                .map_err(|e| format!("{}: cannot cut the partial line: {e}", path.display()))?;
            break;
        }
        complete += bytes.len() as u64;
        let line = String::from_utf8(bytes)
            .map_err(|_| format!("{}:{number}: not UTF-8", path.display()))?;
        if line.trim().is_empty() {
            continue;
        }
        if out.len() == cases {
            return Err(format!(
                "{}:{number}: more result lines than the sweep's {cases} cases",
                path.display()
            ));
        }
        let text = line.trim_end_matches(['\n', '\r']);
        let r = serde_json::from_str(text)
            .map_err(|e| format!("{}:{number}: not a case result: {e}", path.display()))?;
        out.push((r, format!("{text}\n")));
    }
    Ok(out)
}

/// Writes the results sorted by case index (to a temporary file, then renamed over `path`).
pub fn write_sorted(path: &Path, results: &mut [Line]) -> Result<(), String> {
    results.sort_by_key(|r| r.0.index);
    let tmp = path.with_extension("jsonl.tmp");
    let mut f = std::fs::File::create(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
    for r in results.iter() {
        f.write_all(r.1.as_bytes())
            .map_err(|e| format!("{}: {e}", tmp.display()))?;
    }
    f.sync_all()
        .map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display()))
}

/// Reads `dir/sweep.json`, `None` when absent.
pub fn read_manifest(dir: &Path) -> Result<Option<Manifest>, String> {
    let path = dir.join("sweep.json");
    match crate::scene::read_capped_text(&path) {
        Ok(t) => serde_json::from_str(&t)
            .map(Some)
            .map_err(|e| format!("{}: not a sweep manifest: {e}", path.display())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(format!("{}: {e}", path.display())),
    }
}

/// Writes `dir/sweep.json`.
pub fn write_manifest(dir: &Path, m: &Manifest) -> Result<(), String> {
    let path = dir.join("sweep.json");
    let text = serde_json::to_string_pretty(m).unwrap_or_default();
    std::fs::write(&path, text + "\n").map_err(|e| format!("{}: {e}", path.display()))
}
