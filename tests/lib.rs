//! Helpers shared by the workspace integration tests (`tests.rs`): paths to
//! `../shared/data`, synthetic bodies and motions with known answers, and a
//! float comparison that prints both sides.

pub mod bodies;

use std::path::PathBuf;

/// The repository root.
pub fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ lives inside the repository")
        .to_path_buf()
}

/// `../shared/data/<rel>` beside the repository (read-only input laid out by
/// CI and by developers' machines).
pub fn shared_data(rel: &str) -> PathBuf {
    repo_root().join("..").join("shared").join("data").join(rel)
}

/// Asserts `|got - want| <= tol`, printing both values and the difference.
#[track_caller]
pub fn assert_close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, want {want} (diff {:e}, tol {tol:e})",
        got - want
    );
}
