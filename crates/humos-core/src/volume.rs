//! Part volumes by close-translate-fill (METRICS.md 2).
//!
//! Each part of the segmented mesh is an open surface. *Close*: every
//! boundary loop gets a centre vertex (the mean of the loop) and a fan of
//! triangles to it. *Translate*: move the closed part by the mean of its
//! vertices and cap centres. *Fill*: the volume is |sum of v0 . (v1 x v2)| / 6
//! over its triangles. Computed once per sequence, on frame 0.

use glam::DVec3;

use crate::mesh::{Face, vertex};
use crate::segmentation::PartTopology;

/// How a boundary loop's cap fan is closed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CapFan {
    /// All n triangles of an n-vertex loop: the part is watertight.
    Complete,
    /// The HUMOS authors' code: the fan stops one triangle short, omitting
    /// (b_0, b_{n-1}, c), which makes each part 0.5-3 % smaller (METRICS.md 2).
    OmitClosingTriangle,
}

/// The boundary loops of an open surface: edges used by exactly one of
/// `faces`, chained into cycles.
///
/// Each loop runs in the direction its edges have in their faces and starts at
/// its smallest vertex index (loops are listed by that index). Where a vertex
/// has two outgoing boundary edges (a pinched boundary), the smaller next
/// vertex is taken first. A chain that cannot be closed is returned as it is.
///
/// ```
/// // One triangle is its own boundary: a single loop 0 -> 1 -> 2.
/// assert_eq!(humos_core::volume::boundary_loops(&[[0, 1, 2]]), vec![vec![0, 1, 2]]);
/// ```
pub fn boundary_loops(faces: &[Face]) -> Vec<Vec<u32>> {
    // Every directed edge, keyed by its undirected form.
    let mut edges: Vec<([u32; 2], [u32; 2])> = faces
        .iter()
        .flat_map(|&[a, b, c]| [[a, b], [b, c], [c, a]])
        .map(|[a, b]| ([a.min(b), a.max(b)], [a, b]))
        .collect();
    edges.sort_unstable();
    let mut boundary: Vec<[u32; 2]> = Vec::new();
    let mut i = 0;
    while i < edges.len() {
        let mut j = i + 1;
        while j < edges.len() && edges[j].0 == edges[i].0 {
            j += 1;
        }
        if j - i == 1 {
            boundary.push(edges[i].1);
        }
        i = j;
    }
    boundary.sort_unstable();
    let mut used = vec![false; boundary.len()];
    let mut loops = Vec::new();
    for first in 0..boundary.len() {
        if used[first] {
            continue;
        }
        let start = boundary[first][0];
        let mut ring = Vec::new();
        let mut edge = first;
        loop {
            used[edge] = true;
            ring.push(boundary[edge][0]);
            let next = boundary[edge][1];
            if next == start {
                break;
            }
            let from = boundary.partition_point(|e| e[0] < next);
            match (from..boundary.len())
                .take_while(|&k| boundary[k][0] == next)
                .find(|&k| !used[k])
            {
                Some(k) => edge = k,
                None => {
                    ring.push(next);
                    break;
                }
            }
        }
        loops.push(ring);
    }
    loops
}

/// Volume (m^3) of one part of the mesh at `positions` (flat `(V, 3)`,
/// metres), closed with `fan`. An empty part has volume 0.
///
/// The translation and the absolute value of the *sum* follow the authors'
/// code (METRICS.md 2): with [`CapFan::Complete`] the part is closed and the
/// translation changes nothing; with [`CapFan::OmitClosingTriangle`] it
/// decides how much the missing triangles take away.
pub fn part_volume(positions: &[f32], part: &PartTopology, fan: CapFan) -> f64 {
    if part.faces.is_empty() {
        return 0.0;
    }
    let centres: Vec<DVec3> = part
        .loops
        .iter()
        .map(|ring| ring.iter().map(|&v| vertex(positions, v)).sum::<DVec3>() / ring.len() as f64)
        .collect();
    let point_count = part.vertices.len() + centres.len();
    let shift = (part
        .vertices
        .iter()
        .map(|&v| vertex(positions, v))
        .sum::<DVec3>()
        + centres.iter().sum::<DVec3>())
        / point_count as f64;
    let at = |v: u32| vertex(positions, v) - shift;
    let mut six_volume = 0.0;
    for &[a, b, c] in &part.faces {
        six_volume += at(a).dot(at(b).cross(at(c)));
    }
    for (ring, centre) in part.loops.iter().zip(&centres) {
        let c = *centre - shift;
        let n = ring.len();
        let closing = match fan {
            CapFan::Complete => n,
            CapFan::OmitClosingTriangle => n.saturating_sub(1),
        };
        // Triangle i is (b_{i+1}, b_i, c); i = n-1 is the closing (b_0, b_{n-1}, c).
        for i in 0..closing {
            let b_i = at(ring[i]);
            let b_next = at(ring[(i + 1) % n]);
            six_volume += b_next.dot(b_i.cross(c));
        }
    }
    six_volume.abs() / 6.0
}
