//! A cache of [`LapBounds`] in an output folder, so that a study computes each (track, robot,
//! settings) triple once.
//!
//! The key is a 64-bit FNV-1a hash of everything the answer depends on: a format version, the
//! track (name, points, half-widths, as f64 bits), the robot (every field, through its serde
//! form), the MPC's v_max (the only MPC setting the answer reads; the yaw-rate bounds follow
//! from it and the track) and the [`BoundSettings`]. The answer is stored as JSON in
//! `<dir>/bound-cache/<key as 16 hex digits>.json`; a file that does not parse is recomputed
//! and replaced. JSON keeps every f64 to its shortest round-trip decimal, which serde_json
//! parses back to within one unit in the last place.

use super::{for_race_with, BoundError, BoundSettings, LapBounds};
use crate::control::mpc::MpcConfig;
use crate::robot::Robot;
use crate::track::Track;
use std::path::{Path, PathBuf};

/// Bumped whenever the computation changes what it returns for the same inputs.
pub const CACHE_VERSION: &str = "lap-bound-1";

/// Sub-folder of the output folder that holds the cache files.
pub const CACHE_DIR: &str = "bound-cache";

struct Fnv(u64);

impl Fnv {
    fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 ^= u64::from(x);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
    fn f64s(&mut self, xs: impl IntoIterator<Item = f64>) {
        for x in xs {
            self.bytes(&x.to_bits().to_le_bytes());
        }
    }
}

/// The cache key of a (track, robot, MPC, settings) quadruple (see the module documentation).
pub fn cache_key(track: &Track, robot: &Robot, mpc: &MpcConfig, settings: &BoundSettings) -> u64 {
    let mut h = Fnv(0xcbf2_9ce4_8422_2325);
    h.bytes(CACHE_VERSION.as_bytes());
    h.bytes(track.name().as_bytes());
    h.f64s(track.points().iter().flat_map(|p| [p.x, p.y]));
    h.f64s(track.half_widths_left().iter().copied());
    h.f64s(track.half_widths_right().iter().copied());
    // serde_json writes struct fields in declaration order, so equal robots give equal text.
    h.bytes(serde_json::to_string(robot).unwrap_or_default().as_bytes());
    h.f64s([mpc.v_max]);
    h.bytes(
        serde_json::to_string(settings)
            .unwrap_or_default()
            .as_bytes(),
    );
    h.0
}

/// The cache file of `key` under `dir`.
pub fn cache_path(dir: &Path, key: u64) -> PathBuf {
    dir.join(CACHE_DIR).join(format!("{key:016x}.json"))
}

/// [`for_race_with`] through the cache in `dir`: the stored answer when there is one, else
/// computed and stored. The flag is true when the answer came from the cache.
pub fn cached_for_race(
    dir: &Path,
    track: &Track,
    robot: &Robot,
    mpc: &MpcConfig,
    settings: &BoundSettings,
) -> Result<(LapBounds, bool), BoundError> {
    let path = cache_path(dir, cache_key(track, robot, mpc, settings));
    if let Ok(text) = std::fs::read_to_string(&path) {
        if let Ok(b) = serde_json::from_str::<LapBounds>(&text) {
            return Ok((b, true));
        }
    }
    let b = for_race_with(track, robot, mpc, settings)?;
    let folder = dir.join(CACHE_DIR);
    std::fs::create_dir_all(&folder)
        .map_err(|e| BoundError::Cache(format!("cannot create {}: {e}", folder.display())))?;
    let text = serde_json::to_string(&b).map_err(|e| BoundError::Cache(e.to_string()))?;
    std::fs::write(&path, text)
        .map_err(|e| BoundError::Cache(format!("cannot write {}: {e}", path.display())))?;
    Ok((b, false))
}
