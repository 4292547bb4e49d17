//! Design sweeps: a base scene, axes over scene and robot fields by path, sampled as a grid or
//! a Sobol sample, every case run on every named plant, results appended to `results.jsonl`
//! (resumable, shardable across machines, mergeable), and the Pareto front of named objectives.

pub mod adapter;
pub mod case;
pub mod merge;
pub mod pareto;
pub mod path;
pub mod plan;
pub mod results;
pub mod runner;
pub mod sample;
pub mod spec;
pub mod stability;

pub use plan::{load_plan, load_plan_limited, Plan};
pub use runner::{run_plan, Shard};
pub use spec::SweepSpec;
