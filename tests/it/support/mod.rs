//! What several test modules share.

pub mod bundled;
pub mod hostile;
pub mod independent;
pub mod mpc_rig;
pub mod pi;
pub mod scratch;
