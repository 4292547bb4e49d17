//! Scratch directories for tests that write files.

use std::path::PathBuf;

/// An empty directory `diffdrive-<area>-<pid>-<name>` under the system temp dir: removed first
/// if a previous run left it, then created. `area` keeps the test modules apart, `name` the
/// tests of one module, the process id concurrent test runs.
pub fn fresh_dir(area: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("diffdrive-{area}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create a scratch directory under the temp dir");
    dir
}
