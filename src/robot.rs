//! Robot parameters (Table I of the paper) — placeholder, filled in by the foundation commit.
