//! Helpers shared by the workspace integration tests (`tests.rs`): paths to
//! `../shared/data`, synthetic bodies and motions with known answers
//! ([`bodies`]), the example motions of `examples/motions/`
//! ([`example_motions`]), independent float64 re-derivations of the simplest
//! METRICS.md quantities, and float comparisons that print both sides.

pub mod bodies;
pub mod example_motions;
pub mod smpl_fixture;

use std::path::PathBuf;

use glam::DVec3;
use humos_core::mesh::Face;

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

/// Asserts `|got - want| <= rel * |want| + abs`, printing both values.
#[track_caller]
pub fn assert_rel_close(what: &str, got: f64, want: f64, rel: f64, abs: f64) {
    let tol = rel * want.abs() + abs;
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, want {want} (diff {:e}, rel {:e}, tol {tol:e})",
        got - want,
        (got - want) / want
    );
}

/// Position `i` of a flat `(N, 3)` f32 buffer, in f64.
pub fn at(flat: &[f32], i: usize) -> DVec3 {
    DVec3::new(
        f64::from(flat[3 * i]),
        f64::from(flat[3 * i + 1]),
        f64::from(flat[3 * i + 2]),
    )
}

/// Six times the signed volume enclosed by `faces` about the point `about`
/// (divergence theorem: `sum (v0 - o) . ((v1 - o) x (v2 - o))`). For a closed,
/// outward-wound surface it is the same for every `about`.
pub fn six_signed_volume(positions: &[f32], faces: &[Face], about: DVec3) -> f64 {
    faces
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|v| at(positions, v as usize) - about);
            a.dot(b.cross(c))
        })
        .sum()
}

/// Volume (m^3) of a closed, outward-wound surface (divergence theorem).
pub fn closed_volume(positions: &[f32], faces: &[Face]) -> f64 {
    six_signed_volume(positions, faces, DVec3::ZERO) / 6.0
}

/// The centre of mass of METRICS.md 3 from scratch, for a body whose parts
/// are each a *closed* surface (so a part's volume is its divergence-theorem
/// volume, whatever the cap rule): `w_v = vol[p(v)] / n[p(v)]` with p(v) the
/// first part holding v and n[p] the number of distinct vertices of part p;
/// `G = sum w_v x_v / sum w_v`.
pub fn reference_com(positions: &[f32], faces: &[Face], labels: &[u8]) -> DVec3 {
    let vertex_count = positions.len() / 3;
    let mut volume = [0.0f64; 10];
    let mut members = vec![Vec::<usize>::new(); 10];
    let mut first = vec![u8::MAX; vertex_count];
    for p in 0..10u8 {
        let part_faces: Vec<Face> = faces
            .iter()
            .zip(labels)
            .filter(|(_, l)| **l == p)
            .map(|(f, _)| *f)
            .collect();
        volume[usize::from(p)] = closed_volume(positions, &part_faces).abs();
        let mut vertices: Vec<usize> = part_faces.iter().flatten().map(|&v| v as usize).collect();
        vertices.sort_unstable();
        vertices.dedup();
        for &v in &vertices {
            first[v] = first[v].min(p);
        }
        members[usize::from(p)] = vertices;
    }
    let mut moment = DVec3::ZERO;
    let mut total = 0.0;
    for (v, &p) in first.iter().enumerate() {
        if p == u8::MAX {
            continue;
        }
        let w = volume[usize::from(p)] / members[usize::from(p)].len() as f64;
        moment += w * at(positions, v);
        total += w;
    }
    moment / total
}
