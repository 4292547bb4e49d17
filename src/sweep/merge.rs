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
    let mut seen = std::collections::BTreeSet::new();
    if let Some((r, _)) = results.iter().find(|(r, _)| !seen.insert(r.index)) {
        return Err(format!("{}: case {} appears twice", dir.display(), r.index));
    }
    Ok((m, results))
}

/// Joins `dirs` into `out`. Refuses folders of different sweeps (or input files) and a case
/// present in two folders. Returns the merged manifest and the indices of missing cases.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<(Manifest, Vec<usize>), String> {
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
