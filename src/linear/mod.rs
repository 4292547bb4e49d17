//! linear layer.
