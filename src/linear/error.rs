//! The error type shared by the whole linear-systems toolkit.

use thiserror::Error;

/// Everything that can go wrong in the linear-systems toolkit.
///
/// Every user-reachable function returns `Result<_, LinearError>` instead of panicking.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum LinearError {
    /// Two matrices (or a matrix and an index list) do not fit together.
    #[error("dimension mismatch: {0}")]
    DimensionMismatch(String),
    /// A matrix that must be inverted is singular (or numerically singular).
    #[error("singular matrix: {0}")]
    Singular(String),
    /// An input contains NaN or an infinity.
    #[error("non-finite input: {0}")]
    NonFinite(String),
    /// The system is unstable, so the requested quantity (for example the H-infinity norm) is
    /// infinite.
    #[error("unstable system: {0}")]
    Unstable(String),
    /// The closed loop of a feedback interconnection is not well posed (`I - sign*D2*D1` is
    /// singular).
    #[error("algebraic loop: {0}")]
    AlgebraicLoop(String),
    /// The two systems of an interconnection have different sample times (or one is continuous
    /// and the other discrete).
    #[error("sample time mismatch: {0}")]
    SampleTimeMismatch(String),
    /// An argument is outside its valid range (negative sample time, improper transfer
    /// function, index out of range, ...).
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
    /// The system has a pole on the stability boundary (imaginary axis or unit circle), so a
    /// norm over that boundary is not defined.
    #[error("pole on the stability boundary: {0}")]
    PoleOnBoundary(String),
    /// An iterative algorithm (eigenvalue QR iteration, norm iteration) failed to converge.
    #[error("no convergence: {0}")]
    NoConvergence(String),
}

/// Result alias used throughout [`crate::linear`].
pub type Result<T> = std::result::Result<T, LinearError>;
