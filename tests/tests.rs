//! Workspace integration tests, one binary (ripgrep's layout). Modules:
//! - `reference`: the METRICS.md reference vectors in `../shared/data/reference/`.

mod reference;
