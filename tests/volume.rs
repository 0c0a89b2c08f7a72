//! Part volumes by close-translate-fill (METRICS.md 2) against closed forms
//! and an independent divergence-theorem sum.
//!
//! Closure: where parts are cut from one closed surface and two parts share a
//! boundary loop, both close it with the same cap (same vertices, same mean)
//! in opposite directions, so the complete-fan parts add up to the whole
//! polyhedron. The authors' fan omits the triangle (b_0, b_{n-1}, c) of every
//! loop; its share is recomputed here from `boundary_loops` and the translate
//! rule (shift = mean of the part's vertices, each once, and its cap centres).

use glam::DVec3;
use humos_core::mass::MassModel;
use humos_core::mesh::{Face, icosphere, unit_cube};
use humos_core::segmentation::PartTopology;
use humos_core::volume::{CapFan, boundary_loops, part_volume};
use humos_core::{Part, Segmentation};
use humos_tests::bodies::grid_box;
use humos_tests::{assert_rel_close, at, six_signed_volume};

const MASS_KG: f64 = 72.4;

fn segment(positions: &[f32], faces: &[Face], labels: &[u8]) -> Segmentation {
    Segmentation::from_face_labels(labels, faces, positions.len() / 3).expect("valid labels")
}

/// Six times the (translated, signed) contribution of the closing triangles
/// (b_0, b_{n-1}, c) that the authors' fan leaves out, recomputed from the
/// part's faces alone.
fn omitted_six_volume(positions: &[f32], part_faces: &[Face]) -> f64 {
    let loops = boundary_loops(part_faces);
    let centres: Vec<DVec3> = loops
        .iter()
        .map(|ring| {
            ring.iter()
                .map(|&v| at(positions, v as usize))
                .sum::<DVec3>()
                / ring.len() as f64
        })
        .collect();
    let mut vertices: Vec<u32> = part_faces.iter().flatten().copied().collect();
    vertices.sort_unstable();
    vertices.dedup();
    let shift = (vertices
        .iter()
        .map(|&v| at(positions, v as usize))
        .sum::<DVec3>()
        + centres.iter().sum::<DVec3>())
        / (vertices.len() + centres.len()) as f64;
    loops
        .iter()
        .zip(&centres)
        .map(|(ring, c)| {
            let b0 = at(positions, ring[0] as usize) - shift;
            let last = at(positions, ring[ring.len() - 1] as usize) - shift;
            b0.dot(last.cross(*c - shift))
        })
        .sum()
}

/// Checks a partition of a closed outward surface into parts: the complete
/// fans sum to the polyhedral volume, the mass model agrees with
/// `part_volume`, and each omitted-fan volume is the complete one minus the
/// omitted triangles' share. `loop_counts[p]` is the number of boundary loops
/// part p must have (a precondition of the closure argument).
fn check_partition(
    positions: &[f32],
    faces: &[Face],
    labels: &[u8],
    loop_counts: &[(Part, usize)],
) {
    let segmentation = segment(positions, faces, labels);
    let about = at(positions, 0);
    let polyhedron = six_signed_volume(positions, faces, about) / 6.0;
    assert!(polyhedron > 0.0, "outward winding");
    let complete =
        MassModel::new(positions, &segmentation, CapFan::Complete, MASS_KG).expect("has volume");
    let omitted = MassModel::new(
        positions,
        &segmentation,
        CapFan::OmitClosingTriangle,
        MASS_KG,
    )
    .expect("has volume");
    let mut sum = 0.0;
    for &(part, loops) in loop_counts {
        let topology: &PartTopology = segmentation.part(part);
        assert_eq!(topology.loops.len(), loops, "{part}: boundary loops");
        let v_complete = part_volume(positions, topology, CapFan::Complete);
        let v_omitted = part_volume(positions, topology, CapFan::OmitClosingTriangle);
        assert_eq!(
            complete.part_volumes_m3()[part.index()],
            v_complete,
            "{part}"
        );
        assert_eq!(omitted.part_volumes_m3()[part.index()], v_omitted, "{part}");
        let share = omitted_six_volume(positions, &topology.faces) / 6.0;
        assert!(
            share > 0.0,
            "{part}: the omitted triangles hold volume ({share})"
        );
        assert_rel_close(
            &format!("{part}: omitted fan = complete - omitted triangles"),
            v_omitted,
            v_complete - share,
            1e-12,
            1e-15,
        );
        assert!(
            v_omitted < v_complete,
            "{part}: the authors' fan is smaller"
        );
        sum += v_complete;
    }
    assert_rel_close("parts sum to the polyhedron", sum, polyhedron, 1e-12, 0.0);
    assert_rel_close(
        "body volume",
        complete.body_volume_m3(),
        polyhedron,
        1e-12,
        0.0,
    );
}

#[test]
fn box_as_one_part_has_volume_width_height_depth() {
    let (min, max) = ([0.25, -0.5, 0.125], [1.0, 0.25, 0.625]);
    let (positions, faces) = grid_box(min, max, [3, 3, 2]);
    let want = 0.75 * 0.75 * 0.5;
    let segmentation = segment(&positions, &faces, &vec![9; faces.len()]);
    let torso = segmentation.part(Part::Torso);
    assert!(torso.loops.is_empty(), "a closed box has no boundary");
    for fan in [CapFan::Complete, CapFan::OmitClosingTriangle] {
        assert_rel_close("box", part_volume(&positions, torso, fan), want, 1e-12, 0.0);
        let mass = MassModel::new(&positions, &segmentation, fan, MASS_KG).expect("mass");
        assert_rel_close("box body volume", mass.body_volume_m3(), want, 1e-12, 0.0);
    }

    // The unit cube, and the unit cube scaled by (2, 0.5, 0.25) and moved.
    let (cube, cube_faces) = unit_cube();
    let one_part = segment(&cube, &cube_faces, &[0; 12]);
    assert_eq!(
        part_volume(&cube, one_part.part(Part::Head), CapFan::Complete),
        1.0
    );
    let scaled: Vec<f32> = cube
        .chunks_exact(3)
        .flat_map(|p| [2.0 * p[0] + 0.5, 0.5 * p[1] - 1.0, 0.25 * p[2] + 3.0])
        .collect();
    assert_rel_close(
        "scaled cube",
        part_volume(
            &scaled,
            one_part.part(Part::Head),
            CapFan::OmitClosingTriangle,
        ),
        2.0 * 0.5 * 0.25,
        1e-12,
        0.0,
    );
}

#[test]
fn unit_cube_split_by_side_closes_each_side_into_a_flat_zero_volume_part() {
    // Faces come in pairs, one pair per side: bottom, top, front, back, right, left.
    let (positions, faces) = unit_cube();
    let labels: Vec<u8> = (0..12).map(|f| f / 2).collect();
    let segmentation = segment(&positions, &faces, &labels);
    for side in 0..6u8 {
        let part = Part::from_label(side).expect("label");
        let topology = segmentation.part(part);
        assert_eq!(topology.loops.len(), 1, "{part}: one loop");
        let ring = &topology.loops[0];
        // The loop is the side's four corners ...
        let mut corners: Vec<u32> = topology.faces.iter().flatten().copied().collect();
        corners.sort_unstable();
        corners.dedup();
        let mut sorted = ring.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, corners, "{part}: loop vertices");
        // ... starting at the smallest index, in the direction of the faces' edges.
        assert_eq!(ring[0], corners[0], "{part}: loop start");
        for i in 0..ring.len() {
            let edge = [ring[i], ring[(i + 1) % ring.len()]];
            let in_a_face = topology
                .faces
                .iter()
                .any(|f| (0..3).any(|k| [f[k], f[(k + 1) % 3]] == edge));
            assert!(in_a_face, "{part}: loop edge {edge:?} runs as in its face");
        }
        // A flat part closed by a flat cap encloses nothing: translated by the
        // mean of its points, every triangle lies in a plane through the origin.
        for fan in [CapFan::Complete, CapFan::OmitClosingTriangle] {
            let v = part_volume(&positions, topology, fan);
            assert!(v.abs() < 1e-15, "{part} {fan:?}: volume {v}");
        }
    }
    // By hand: the bottom's faces [0,2,1], [0,3,2] leave edges 2->1, 1->0,
    // 0->3, 3->2; chained from vertex 0: 0 -> 3 -> 2 -> 1.
    assert_eq!(segmentation.part(Part::Head).loops, vec![vec![0, 3, 2, 1]]);
}

#[test]
fn box_cut_into_three_slabs_closes_each_slab_to_its_volume() {
    // 0.75 x 0.5 x 0.25, cut at x = 0.25 and x = 0.5 along the grid.
    let (positions, faces) = grid_box([0.0, 0.0, 0.0], [0.75, 0.5, 0.25], [3, 2, 2]);
    let labels: Vec<u8> = faces
        .iter()
        .map(|f| {
            let cx = f.iter().map(|&v| at(&positions, v as usize).x).sum::<f64>() / 3.0;
            [0u8, 5, 9][((cx / 0.25).floor() as usize).min(2)]
        })
        .collect();
    check_partition(
        &positions,
        &faces,
        &labels,
        &[(Part::Head, 1), (Part::RightLowerLeg, 2), (Part::Torso, 1)],
    );
    let segmentation = segment(&positions, &faces, &labels);
    for part in [Part::Head, Part::RightLowerLeg, Part::Torso] {
        assert_rel_close(
            &format!("slab {part}"),
            part_volume(&positions, segmentation.part(part), CapFan::Complete),
            0.25 * 0.5 * 0.25,
            1e-12,
            0.0,
        );
    }
}

#[test]
fn icosphere_halves_close_to_the_polyhedron() {
    let centre = [0.25, -0.125, 0.75];
    let (positions, faces) = icosphere(centre, 0.5, 2);
    // Cut off the sign of x (a little off the symmetry plane, so that no
    // face's centroid sits on it).
    let labels: Vec<u8> = faces
        .iter()
        .map(|f| {
            let cx = f.iter().map(|&v| at(&positions, v as usize).x).sum::<f64>() / 3.0;
            if cx - centre[0] > 0.03 { 2 } else { 7 }
        })
        .collect();
    check_partition(
        &positions,
        &faces,
        &labels,
        &[(Part::LeftBicep, 1), (Part::RightThigh, 1)],
    );
    let segmentation = segment(&positions, &faces, &labels);
    let mut a = segmentation.part(Part::LeftBicep).loops[0].clone();
    let mut b = segmentation.part(Part::RightThigh).loops[0].clone();
    a.sort_unstable();
    b.sort_unstable();
    assert_eq!(a, b, "the halves share their boundary loop");
}

#[test]
fn icosphere_bands_close_to_the_polyhedron() {
    let centre = [0.25, -0.125, 0.75];
    let (positions, faces) = icosphere(centre, 0.5, 2);
    // Three bands along z: a bottom cap, a belt with two loops, a top cap.
    let labels: Vec<u8> = faces
        .iter()
        .map(|f| {
            let cz = f.iter().map(|&v| at(&positions, v as usize).z).sum::<f64>() / 3.0 - centre[2];
            if cz < -0.2 {
                0
            } else if cz > 0.2 {
                1
            } else {
                5
            }
        })
        .collect();
    check_partition(
        &positions,
        &faces,
        &labels,
        &[
            (Part::Head, 1),
            (Part::RightBicep, 1),
            (Part::RightLowerLeg, 2),
        ],
    );
    // The polyhedron is inscribed in the sphere.
    let sphere = 4.0 / 3.0 * std::f64::consts::PI * 0.125;
    let polyhedron = six_signed_volume(&positions, &faces, DVec3::from_array(centre)) / 6.0;
    assert!(polyhedron < sphere && polyhedron > 0.95 * sphere);
}
