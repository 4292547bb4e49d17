//! scene layer.
