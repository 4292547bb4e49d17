//! Joining shard folders into one results folder, and comparing two results folders.

use super::results::{read_manifest, read_results, write_manifest, write_sorted, Line, Manifest};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Reads a results folder: its manifest and results.
pub fn read_dir(dir: &Path) -> Result<(Manifest, Vec<Line>), String> {
    let m = read_manifest(dir)?.ok_or_else(|| {
        format!(
            "{}: no sweep.json, not a sweep results folder",
            dir.display()
        )
    })?;
    let results = read_results(&dir.join("results.jsonl"), m.cases)?;
    if let Some((r, _)) = results.iter().find(|(r, _)| r.hash != m.hash) {
        return Err(format!(
            "{}: case {} has hash {}, the folder's sweep has {}",
            dir.display(),
            r.index,
            r.hash,
            m.hash
        ));
    }
    check_rows(dir, &m, &results)?;
    let mut seen = std::collections::BTreeSet::new();
    if let Some((r, _)) = results.iter().find(|(r, _)| !seen.insert(r.index)) {
        return Err(format!("{}: case {} appears twice", dir.display(), r.index));
    }
    Ok((m, results))
}

/// Checks every row of a results folder against its own sweep: the case index is one of the
/// sweep's cases, the sample and plant are the ones that index stands for
/// (`index = sample * plants + plant`), and a folder whose manifest names a shard holds only
/// that shard's cases.
fn check_rows(dir: &Path, m: &Manifest, results: &[Line]) -> Result<(), String> {
    let file = dir.join("results.jsonl");
    let plants = &m.spec.plants;
    if plants.is_empty() {
        return Err(format!(
            "{}: the manifest's sweep has no plants",
            dir.join("sweep.json").display()
        ));
    }
    for (r, _) in results {
        let i = r.index;
        if i >= m.cases {
            return Err(format!(
                "{}: case {i} is beyond the sweep's {} cases",
                file.display(),
                m.cases
            ));
        }
        let (sample, plant) = (i / plants.len(), plants[i % plants.len()].name());
        if r.sample != sample || r.plant != plant {
            return Err(format!(
                "{}: case {i} is sample {} on plant {}, but case {i} of the sweep is sample \
                 {sample} on plant {plant}",
                file.display(),
                r.sample,
                r.plant
            ));
        }
        if let Some((k, n)) = m.shard {
            if n == 0 || i % n != k {
                return Err(format!(
                    "{}: case {i} is not in shard {k}/{n}, which sweep.json says the folder holds",
                    file.display()
                ));
            }
        }
    }
    Ok(())
}

/// The same folder, compared by canonical path when both exist.
fn same_folder(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
}

/// Joins `dirs` into `out`. Refuses folders of different sweeps (or input files), a row that
/// is not a case of its folder's sweep, a case present in two folders, an `out` that is one of
/// `dirs`, and, unless `force`, an `out` holding results of another sweep. Returns the merged
/// manifest and the indices of missing cases.
pub fn merge(dirs: &[PathBuf], out: &Path, force: bool) -> Result<(Manifest, Vec<usize>), String> {
    if let Some(d) = dirs.iter().find(|d| same_folder(d, out)) {
        return Err(format!(
            "--out {} is the input folder {}; merge into a new folder",
            out.display(),
            d.display()
        ));
    }
    let mut first: Option<(PathBuf, Manifest)> = None;
    let mut all: BTreeMap<usize, (PathBuf, Line)> = BTreeMap::new();
    for d in dirs {
        let (m, results) = read_dir(d)?;
        if let Some((fd, fm)) = &first {
            if fm.hash != m.hash || fm.cases != m.cases {
                return Err(format!(
                    "{} and {} hold different sweeps (hash {} vs {}); refusing to mix them",
                    fd.display(),
                    d.display(),
                    fm.hash,
                    m.hash
                ));
            }
        } else {
            first = Some((d.clone(), m));
        }
        for line in results {
            let i = line.0.index;
            if let Some((other, _)) = all.get(&i) {
                return Err(format!(
                    "case {i} is in both {} and {}; refusing duplicate cases",
                    other.display(),
                    d.display()
                ));
            }
            all.insert(i, (d.clone(), line));
        }
    }
    let (_, mut manifest) = first.ok_or("no folders to merge")?;
    manifest.shard = None;
    let missing: Vec<usize> = (0..manifest.cases)
        .filter(|i| !all.contains_key(i))
        .collect();
    if let Some(old) = read_manifest(out)? {
        if old.hash != manifest.hash && !force {
            return Err(format!(
                "--out {} holds results of another sweep (hash {}, the merged sweep has {}); \
                 refusing to replace them (use a new folder, or --force to replace them)",
                out.display(),
                old.hash,
                manifest.hash
            ));
        }
    }
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    write_manifest(out, &manifest)?;
    let mut lines: Vec<Line> = all.into_values().map(|(_, l)| l).collect();
    write_sorted(&out.join("results.jsonl"), &mut lines)?;
    Ok((manifest, missing))
}

/// The differences between two results folders, timings ignored: the sweep's hash, the set of
/// cases, and every case's fields.
pub fn compare(a: &Path, b: &Path) -> Result<Vec<String>, String> {
    let (ma, ra) = read_dir(a)?;
    let (mb, rb) = read_dir(b)?;
    let mut diffs = Vec::new();
    if ma.hash != mb.hash {
        diffs.push(format!("sweep hash {} vs {}", ma.hash, mb.hash));
    }
    let index = |r: &[Line]| -> BTreeMap<usize, super::results::CaseResult> {
        r.iter()
            .map(|(c, _)| (c.index, c.without_timings()))
            .collect()
    };
    let (ia, ib) = (index(&ra), index(&rb));
    for (i, ca) in &ia {
        match ib.get(i) {
            None => diffs.push(format!("case {i} only in {}", a.display())),
            Some(cb) if cb != ca => diffs.push(format!(
                "case {i} differs:\n  {}\n  {}",
                serde_json::to_string(ca).unwrap_or_default(),
                serde_json::to_string(cb).unwrap_or_default()
            )),
            Some(_) => {}
        }
    }
    for i in ib.keys().filter(|i| !ia.contains_key(i)) {
        diffs.push(format!("case {i} only in {}", b.display()));
    }
    Ok(diffs)
}
