//! The three sources of a segmentation (METRICS.md 1): labels per face or
//! per vertex, the authors' part vertex-id JSON, and skinning weights with
//! joint names.

use humos_core::mass::MassModel;
use humos_core::mesh::unit_cube;
use humos_core::segmentation::{SegmentationError, SegmentationSource};
use humos_core::volume::CapFan;
use humos_core::{Part, Segmentation};
use humos_tests::assert_close;

/// A strip of two triangles sharing the edge 1-2: faces (0, 1, 2), (2, 1, 3).
fn strip() -> Vec<[u32; 3]> {
    vec![[0, 1, 2], [2, 1, 3]]
}

#[test]
fn vertex_labels_give_each_face_its_majority_part() {
    // Vertex 0: head; 1, 2: torso; 3: leftThigh. Face 0 has two torso
    // vertices, face 1 too (1 and 2).
    let s = Segmentation::from_vertex_labels(&[0, 9, 9, 8], &strip()).expect("valid labels");
    assert_eq!(s.face_part(0), Some(Part::Torso));
    assert_eq!(s.face_part(1), Some(Part::Torso));
    assert_eq!(s.source(), SegmentationSource::VertexLabels);
    // Three different labels: the first part in METRICS.md order wins.
    let s = Segmentation::from_vertex_labels(&[8, 0, 3, 3], &strip()).expect("valid");
    assert_eq!(s.face_part(0), Some(Part::Head));
}

#[test]
fn wide_labels_are_read_per_face_or_per_vertex_by_their_count() {
    let faces = strip();
    let per_face = Segmentation::from_labels(&[1, 2], &faces, 4).expect("per face");
    assert_eq!(per_face.source(), SegmentationSource::FaceLabels);
    assert_eq!(per_face.face_part(1), Some(Part::LeftBicep));
    let per_vertex = Segmentation::from_labels(&[1, 1, 1, 2], &faces, 4).expect("per vertex");
    assert_eq!(per_vertex.source(), SegmentationSource::VertexLabels);
    let err = Segmentation::from_labels(&[1, 2, 3], &faces, 4).expect_err("3 labels");
    assert!(err.to_string().contains("3 labels"), "{err}");
    let err = Segmentation::from_labels(&[1, 10], &faces, 4).expect_err("label 10");
    assert!(
        matches!(
            err,
            SegmentationError::BadLabel {
                index: 1,
                label: 10
            }
        ),
        "{err:?}"
    );
}

#[test]
fn authors_json_counts_a_repeated_vertex_twice_and_gives_shared_faces_to_the_first_part() {
    let (positions, faces) = unit_cube();
    // Every vertex in torso; vertex 0 listed twice; the whole cube also in
    // head, which comes first in METRICS.md order and so takes every face.
    let json = r#"{"torso": [0, 0, 1, 2, 3, 4, 5, 6, 7], "head": [0, 1, 2, 3, 4, 5, 6, 7]}"#;
    let s = humos_io::segmentation_json::parse(json, &faces, 8).expect("valid JSON");
    assert_eq!(s.source(), SegmentationSource::VertexLists);
    assert!((0..12).all(|f| s.face_part(f) == Some(Part::Head)));
    assert_eq!(s.part(Part::Torso).vertices.len(), 9, "the repeat is kept");
    assert!(s.part(Part::Torso).faces.is_empty());
    // Head is the closed cube: volume 1 m^3, all the mass.
    let mass = MassModel::new(&positions, &s, CapFan::Complete, 72.4).expect("mass");
    assert_close(
        "head volume",
        mass.part_volumes_m3()[Part::Head.index()],
        1.0,
        1e-12,
    );
    assert_close(
        "total",
        mass.vertex_mass_kg().iter().sum::<f64>(),
        72.4,
        1e-9,
    );
}

#[test]
fn authors_json_errors_name_the_problem() {
    let (_, faces) = unit_cube();
    let unknown = humos_io::segmentation_json::parse(r#"{"tail": [0]}"#, &faces, 8)
        .expect_err("unknown part");
    assert!(unknown.to_string().contains("\"tail\""), "{unknown}");
    let out_of_range =
        humos_io::segmentation_json::parse(r#"{"head": [8]}"#, &faces, 8).expect_err("vertex 8");
    assert!(
        out_of_range.to_string().contains("vertex 8"),
        "{out_of_range}"
    );
    let not_ids = humos_io::segmentation_json::parse(r#"{"head": [-1]}"#, &faces, 8)
        .expect_err("negative id");
    assert!(not_ids.to_string().contains("-1"), "{not_ids}");
}

#[test]
fn skinning_weights_pick_each_faces_heaviest_joint_and_map_names_to_parts() {
    let names: Vec<String> = ["pelvis", "left_hip", "head"].map(String::from).to_vec();
    // Rows: vertex -> weights of (pelvis, left_hip, head).
    #[rustfmt::skip]
    let weights = [
        0.5, 0.5, 0.0, // vertex 0
        0.5, 0.5, 0.0, // vertex 1: face 0 ties pelvis and left_hip
        0.5, 0.5, 0.0, // vertex 2
        0.0, 0.1, 0.9, // vertex 3: face 1 sums to (1.0, 1.1, 0.9)
    ];
    let s =
        Segmentation::from_skinning_weights(&weights, &names, &strip(), &[]).expect("mapped names");
    assert_eq!(s.source(), SegmentationSource::SkinningWeights);
    assert_eq!(
        s.face_part(0),
        Some(Part::Torso),
        "a tie goes to the lower joint index"
    );
    assert_eq!(s.face_part(1), Some(Part::LeftThigh));
    // A user mapping overrides the built-in names.
    let s = Segmentation::from_skinning_weights(
        &weights,
        &names,
        &strip(),
        &[("left_hip".to_string(), Part::RightThigh)],
    )
    .expect("mapped");
    assert_eq!(s.face_part(1), Some(Part::RightThigh));
}

#[test]
fn unmapped_joints_that_dominate_a_face_are_named_in_the_error() {
    let names: Vec<String> = ["Hips", "tail_01", "ear_l"].map(String::from).to_vec();
    #[rustfmt::skip]
    let weights = [
        0.0, 1.0, 0.0,
        0.0, 1.0, 0.0,
        0.0, 1.0, 0.0,
        1.0, 0.0, 0.0,
    ];
    let err = Segmentation::from_skinning_weights(&weights, &names, &strip(), &[])
        .expect_err("tail_01 is no body part");
    let message = err.to_string();
    assert!(message.contains("tail_01"), "{message}");
    assert!(
        !message.contains("ear_l"),
        "ear_l dominates no face: {message}"
    );
    let err = Segmentation::from_skinning_weights(&weights[..11], &names, &strip(), &[])
        .expect_err("11 weights");
    assert!(err.to_string().contains("11 values"), "{err}");
}
