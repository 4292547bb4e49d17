//! Running a plan's cases (one shard of them) on a thread pool into a results folder, appending
//! each result as it finishes and skipping cases the folder already holds.

use super::adapter::run_one;
use super::plan::Plan;
use super::results::{
    read_manifest, read_results, write_manifest, write_sorted, CaseResult, Manifest,
};
use super::stability::stability_facts;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;
use std::sync::Mutex;

/// Shard `k` of `n`: the cases i with i mod n = k.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 0-based.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

impl Shard {
    /// Every case.
    pub const ALL: Shard = Shard { k: 0, n: 1 };

    /// Parses `K/N` (0 <= K < N).
    pub fn parse(s: &str) -> Result<Shard, String> {
        let bad = || format!("--shard: expected K/N with 0 <= K < N, got `{s}`");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if n == 0 || k >= n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }

    /// Whether case `i` is in this shard.
    pub fn holds(&self, i: usize) -> bool {
        i % self.n == self.k
    }
}

/// Why a sweep run stopped.
#[derive(Debug, PartialEq)]
pub enum RunError {
    /// The folder belongs to another sweep, other input files or another shard (exit 2).
    Refused(String),
    /// Writing or reading the folder failed (exit 1).
    Io(String),
}

/// What a run did.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    /// Cases of this shard.
    pub in_shard: usize,
    /// Of them, already in the folder before this run.
    pub already_done: usize,
    /// Run now.
    pub ran: usize,
}

/// Runs case `index` of the plan (its scene was checked when the plan was made); a race's
/// lap-time bounds are cached in `bounds_cache` (the sweep's folder).
pub fn run_case(
    plan: &Plan,
    index: usize,
    bounds_cache: Option<&Path>,
) -> Result<CaseResult, String> {
    let case = plan.case(index);
    let scene = plan.scene(case.sample)?;
    let t0 = std::time::Instant::now();
    let out = run_one(&scene, case.plant, bounds_cache);
    let mut timings: BTreeMap<String, f64> = out
        .timings
        .into_iter()
        .filter(|(_, v)| v.is_finite())
        .collect();
    timings.insert("case_s".into(), t0.elapsed().as_secs_f64());
    let params = plan
        .spec
        .axes
        .iter()
        .zip(plan.sample_values(case.sample))
        .map(|(a, v)| (a.field.clone(), v))
        .collect();
    Ok(CaseResult {
        hash: plan.hash.clone(),
        index,
        sample: case.sample,
        plant: case.plant.name().to_string(),
        params,
        label: out.label,
        outcome: out.outcome,
        flags: out.flags,
        notes: out.notes,
        metrics: out.metrics,
        stability: stability_facts(&scene, plan.spec.stability_omega),
        timings,
    })
}

/// Runs the shard's missing cases into `dir` on `jobs` threads; `on_case` is called after each
/// (for a progress bar) with the number finished so far.
pub fn run_plan(
    plan: &Plan,
    dir: &Path,
    shard: Shard,
    jobs: usize,
    on_start: impl FnOnce(&RunSummary),
    on_case: impl Fn() + Sync,
) -> Result<RunSummary, RunError> {
    prepare_folder(plan, dir, shard)?;
    let path = dir.join("results.jsonl");
    let done = read_results(&path, plan.case_count()).map_err(RunError::Io)?;
    if let Some((r, _)) = done.iter().find(|(r, _)| r.hash != plan.hash) {
        return Err(RunError::Refused(format!(
            "{}: case {} has hash {}, not {}",
            path.display(),
            r.index,
            r.hash,
            plan.hash
        )));
    }
    let have: std::collections::BTreeSet<usize> = done.iter().map(|(r, _)| r.index).collect();
    let todo: Vec<usize> = (0..plan.case_count())
        .filter(|&i| shard.holds(i) && !have.contains(&i))
        .collect();
    let summary = RunSummary {
        in_shard: (0..plan.case_count()).filter(|&i| shard.holds(i)).count(),
        already_done: have.len(),
        ran: todo.len(),
    };
    on_start(&summary);
    let failures = run_cases(plan, &path, &todo, jobs, on_case)?;
    if let Some(e) = failures.first() {
        return Err(RunError::Io(e.clone()));
    }
    let mut all = read_results(&path, plan.case_count()).map_err(RunError::Io)?;
    write_sorted(&path, &mut all).map_err(RunError::Io)?;
    Ok(summary)
}

/// Creates `dir` and writes the plan's manifest there, after checking that the folder holds
/// no results of another sweep or shard.
fn prepare_folder(plan: &Plan, dir: &Path, shard: Shard) -> Result<(), RunError> {
    std::fs::create_dir_all(dir).map_err(|e| RunError::Io(format!("{}: {e}", dir.display())))?;
    let manifest = Manifest {
        hash: plan.hash.clone(),
        spec: plan.spec.clone(),
        cases: plan.case_count(),
        shard: (shard != Shard::ALL).then_some((shard.k, shard.n)),
    };
    if let Some(old) = read_manifest(dir).map_err(RunError::Io)? {
        if old.hash != manifest.hash {
            return Err(RunError::Refused(format!(
                "{} holds results of another sweep or of changed input files (hash {} here, \
                 {} now); use a new --out folder",
                dir.display(),
                old.hash,
                manifest.hash
            )));
        }
        if old.shard != manifest.shard {
            return Err(RunError::Refused(format!(
                "{} holds shard {:?}, not {:?}",
                dir.display(),
                old.shard,
                manifest.shard
            )));
        }
    }
    write_manifest(dir, &manifest).map_err(RunError::Io)
}

/// Runs the cases `todo` on `jobs` threads, appending each result to `path` as it finishes;
/// returns the failures, one message per failed case.
fn run_cases(
    plan: &Plan,
    path: &Path,
    todo: &[usize],
    jobs: usize,
    on_case: impl Fn() + Sync,
) -> Result<Vec<String>, RunError> {
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .map_err(|e| RunError::Io(format!("{}: {e}", path.display())))?;
    let file = Mutex::new(file);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| RunError::Io(format!("cannot start {jobs} threads: {e}")))?;
    Ok(pool.install(|| {
        todo.par_iter()
            .filter_map(|&i| {
                let r = run_case(plan, i, path.parent()).and_then(|r| {
                    let mut f = file.lock().map_err(|_| "a writer panicked".to_string())?;
                    f.write_all(r.to_line().as_bytes())
                        .and_then(|()| f.flush())
                        .map_err(|e| format!("{}: {e}", path.display()))
                });
                on_case();
                r.err().map(|e| format!("case {i}: {e}"))
            })
            .collect()
    }))
}
