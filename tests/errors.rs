//! Bad input is a typed error whose message names the field (or the value)
//! at fault; a body part without faces is a warning, not an error.

use humos_core::mass::MassModel;
use humos_core::mesh::unit_cube;
use humos_core::motion::MotionError;
use humos_core::protocol::ProtocolError;
use humos_core::segmentation::SegmentationError;
use humos_core::volume::CapFan;
use humos_core::{
    Error, Evaluator, Joints, Motion, Part, Protocol, Segmentation, Warning, evaluate,
};
use humos_io::{LoadOptions, load_motion};
use humos_tests::bodies::{humanoid, static_track};
use humos_tests::{assert_rel_close, closed_volume};
use npyz::WriterBuilder;

fn cube_frames(frames: usize) -> Vec<f32> {
    let (positions, _) = unit_cube();
    (0..frames)
        .flat_map(|_| positions.iter().copied())
        .collect()
}

#[track_caller]
fn assert_mentions(error: &impl std::fmt::Display, words: &[&str]) {
    let message = error.to_string();
    for word in words {
        assert!(
            message.contains(word),
            "{message:?} should mention {word:?}"
        );
    }
}

#[test]
fn a_vertex_buffer_that_does_not_split_into_frames_is_an_error() {
    let (_, faces) = unit_cube();
    let e = Motion::new(vec![0.0; 10], 3, faces.clone(), 20.0).expect_err("10 values, 3 frames");
    assert_eq!(e, MotionError::VertexBufferLength { len: 10, frames: 3 });
    assert_mentions(&e, &["vertices", "10", "3 frames"]);
    let e = Motion::new(Vec::new(), 3, faces.clone(), 20.0).expect_err("empty");
    assert!(matches!(e, MotionError::Empty { .. }));
    assert_mentions(&e, &["vertices", "empty"]);
    let e = Motion::new(cube_frames(3), 0, faces, 20.0).expect_err("zero frames");
    assert!(matches!(e, MotionError::Empty { frames: 0, .. }));
    // Joints with the wrong number of frames.
    let joints = Joints::new(vec![0.0; 12], 2, None).expect("2 frames of 2 joints");
    let motion = Motion::new(cube_frames(3), 3, unit_cube().1, 20.0).expect("valid");
    let e = motion
        .with_joints(joints)
        .expect_err("2 joint frames for 3");
    assert_eq!(
        e,
        MotionError::JointFrames {
            joint_frames: 2,
            frames: 3
        }
    );
    assert_mentions(&e, &["joints", "2 frames"]);
    let e = Joints::new(vec![0.0; 12], 2, Some(vec!["a".into()])).expect_err("1 name, 2 joints");
    assert_mentions(&e, &["joint_names", "1 names", "2 joints"]);
}

#[test]
fn a_face_out_of_range_is_an_error() {
    let (_, mut faces) = unit_cube();
    faces.push([0, 1, 8]);
    let e = Motion::new(cube_frames(3), 3, faces.clone(), 20.0).expect_err("vertex 8 of 8");
    assert_eq!(
        e,
        MotionError::FaceOutOfRange {
            face: 12,
            vertex: 8,
            vertex_count: 8
        }
    );
    assert_mentions(&e, &["faces", "face 12", "vertex 8", "8 vertices"]);
    let e = Segmentation::from_face_labels(&[0; 13], &faces, 8).expect_err("vertex 8 of 8");
    assert_mentions(&e, &["faces", "face 12"]);
    let e = Motion::new(cube_frames(3), 3, Vec::new(), 20.0).expect_err("no faces");
    assert_eq!(e, MotionError::NoFaces);
    assert_mentions(&e, &["faces"]);
}

#[test]
fn nan_or_infinite_positions_are_an_error() {
    let (_, faces) = unit_cube();
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let mut positions = cube_frames(3);
        positions[8 * 3 + 5 * 3 + 2] = bad; // frame 1, vertex 5, z
        let e = Motion::new(positions, 3, faces.clone(), 20.0).expect_err("non-finite");
        assert_eq!(
            e,
            MotionError::NonFinite {
                field: "vertices",
                frame: 1,
                index: 5
            }
        );
        assert_mentions(&e, &["vertices", "non-finite", "frame 1", "index 5"]);
        let mut joints = vec![0.0f32; 3 * 4 * 3];
        joints[2 * 12 + 3 * 3] = bad; // frame 2, joint 3
        let e = Joints::new(joints, 3, None).expect_err("non-finite joint");
        assert_mentions(&e, &["joints", "frame 2", "index 3"]);
    }
    for fps in [0.0, -20.0, f64::NAN, f64::INFINITY] {
        let e = Motion::new(cube_frames(3), 3, faces.clone(), fps).expect_err("bad fps");
        assert!(matches!(e, MotionError::InvalidFps { .. }));
        assert_mentions(&e, &["fps"]);
    }
}

#[test]
fn fewer_than_three_frames_is_an_error_also_after_resampling() {
    let body = humanoid();
    let two = body.motion(&static_track(&body, 2, 20.0));
    for protocol in [Protocol::humos(), Protocol::exact()] {
        let e = evaluate(&two, &protocol).expect_err("2 frames");
        assert_eq!(e, Error::TooFewFrames { frames: 2 });
        assert_mentions(&e, &["2 evaluated frame", "at least 3"]);
    }
    // Three (and four) frames at 60 fps are enough for `exact` but become one
    // (and two) frames at humos's 20 fps.
    for (source, evaluated) in [(3, 1), (4, 2)] {
        let motion = body.motion(&static_track(&body, source, 60.0));
        let e = evaluate(&motion, &Protocol::humos()).expect_err("too short at 20 fps");
        assert_eq!(e, Error::TooFewFrames { frames: evaluated });
        assert!(evaluate(&motion, &Protocol::exact()).is_ok());
    }
    let seven = body.motion(&static_track(&body, 7, 60.0));
    assert_eq!(
        evaluate(&seven, &Protocol::humos())
            .expect("3 frames")
            .frames,
        3
    );
}

#[test]
fn an_unknown_protocol_or_a_bad_parameter_is_an_error() {
    let e = Protocol::from_name("foo").expect_err("no such preset");
    assert_eq!(e, ProtocolError::Unknown { name: "foo".into() });
    assert_mentions(&e, &["\"foo\"", "humos", "exact"]);
    assert_eq!(
        Protocol::from_name("HUMOS").expect("any case"),
        Protocol::humos()
    );
    let e = Evaluator::new(Protocol {
        mass_kg: -1.0,
        ..Protocol::humos()
    })
    .expect_err("negative mass");
    assert!(matches!(
        e,
        Error::Protocol(ProtocolError::Parameter {
            parameter: "mass_kg",
            ..
        })
    ));
    assert_mentions(&e, &["mass_kg", "-1"]);
    let e = Evaluator::new(Protocol {
        eval_fps: Some(0.0),
        ..Protocol::humos()
    })
    .expect_err("zero fps");
    assert_mentions(&e, &["eval_fps"]);
}

#[test]
fn bad_segmentations_are_errors() {
    let (positions, faces) = unit_cube();
    let e = Segmentation::from_face_labels(&[12; 12], &faces, 8).expect_err("label 12");
    assert_eq!(
        e,
        SegmentationError::BadLabel {
            index: 0,
            label: 12
        }
    );
    assert_mentions(&e, &["parts", "label 12", "0..=9"]);
    let e = Segmentation::from_face_labels(&[0; 5], &faces, 8).expect_err("5 labels");
    assert_mentions(&e, &["parts", "5 labels", "12", "8"]);
    let e = Segmentation::from_labels(&[-1; 12], &faces, 8).expect_err("label -1");
    assert_mentions(&e, &["label -1"]);

    let motion = Motion::new(cube_frames(3), 3, faces.clone(), 20.0).expect("valid");
    let e = evaluate(&motion, &Protocol::humos()).expect_err("no segmentation");
    assert_eq!(e, Error::MissingSegmentation);
    assert_mentions(&e, &["segmentation"]);
    // A segmentation of another mesh.
    let (_, other) = humos_core::mesh::icosphere([0.0; 3], 1.0, 0);
    let e = motion
        .clone()
        .with_segmentation(Segmentation::from_face_labels(&[0; 20], &other, 12).expect("valid"))
        .expect_err("20 faces for 12");
    assert_mentions(&e, &["segmentation", "20 faces", "12"]);
    // Every part flat (the cube cut into its sides): no volume, no mass.
    let sides: Vec<u8> = (0..12).map(|f| f / 2).collect();
    let flat = Segmentation::from_face_labels(&sides, &faces, 8).expect("valid");
    let e = MassModel::new(&positions, &flat, CapFan::Complete, 72.4).expect_err("flat parts");
    assert_eq!(e, Error::ZeroMass);
    let e = evaluate(
        &motion.with_segmentation(flat).expect("fits"),
        &Protocol::humos(),
    )
    .expect_err("flat parts");
    assert_eq!(e, Error::ZeroMass);
    assert_mentions(&e, &["zero volume", "mass"]);
}

#[test]
fn a_part_without_faces_is_a_warning_and_weighs_nothing() {
    let legs = [
        Part::RightLowerLeg,
        Part::LeftLowerLeg,
        Part::RightThigh,
        Part::LeftThigh,
    ];
    let body = humanoid().only_parts(&legs);
    assert_eq!(body.vertex_count(), 4 * 18);
    let motion = body.motion(&static_track(&body, 5, 20.0));
    let missing = vec![
        Part::Head,
        Part::RightBicep,
        Part::LeftBicep,
        Part::RightForeArm,
        Part::LeftForeArm,
        Part::Torso,
    ];
    for protocol in [Protocol::humos(), Protocol::exact()] {
        let result = evaluate(&motion, &protocol).expect("legs alone evaluate");
        assert!(
            result
                .warnings
                .contains(&Warning::EmptyParts(missing.clone())),
            "{:?}",
            result.warnings
        );
        let warning = Warning::EmptyParts(missing.clone()).to_string();
        assert!(
            warning.contains("head") && warning.contains("torso") && warning.contains("mass zero")
        );
        for part in Part::ALL {
            let volume = result.part_volumes_m3[part.index()];
            if missing.contains(&part) {
                assert_eq!(volume, 0.0, "{part}");
            } else {
                let faces: Vec<_> = body
                    .faces
                    .iter()
                    .zip(&body.labels)
                    .filter(|(_, l)| usize::from(**l) == part.index())
                    .map(|(f, _)| *f)
                    .collect();
                let want = closed_volume(&body.positions, &faces);
                assert_rel_close(&format!("{part}"), volume, want, 1e-12, 0.0);
            }
        }
        // Legs standing on their own feet are stable.
        assert_eq!(result.metrics.dyn_stability_pct, 100.0);
    }
    let mass = MassModel::new(
        &body.positions,
        &body.segmentation(),
        CapFan::Complete,
        72.4,
    )
    .expect("the legs have mass");
    assert_rel_close("mass", mass.vertex_mass_kg().iter().sum(), 72.4, 1e-12, 0.0);
}

/// Writes an npz of float32 arrays `(name, shape, values)`.
fn write_npz(path: &std::path::Path, arrays: &[(&str, Vec<u64>, Vec<f32>)]) {
    let mut npz = npyz::npz::NpzWriter::create(path).expect("create npz");
    for (name, shape, values) in arrays {
        let mut w = npz
            .array::<f32>(name, Default::default())
            .expect("entry")
            .default_dtype()
            .shape(shape)
            .begin_nd()
            .expect("begin");
        w.extend(values.iter().copied()).expect("write");
        w.finish().expect("finish");
    }
}

#[test]
fn loader_errors_name_the_file_and_the_field() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (_, faces) = unit_cube();
    let faces: Vec<f32> = faces.iter().flatten().map(|&v| v as f32).collect();
    let vertices = |bad: bool| {
        let mut v = cube_frames(3);
        if bad {
            v[4] = f32::NAN;
        }
        (String::from("vertices"), vec![3, 8, 3], v)
    };

    let path = dir.path().join("no_faces.npz");
    let (name, shape, values) = vertices(false);
    write_npz(&path, &[(&name, shape, values)]);
    let e = load_motion(&path, &LoadOptions::default()).expect_err("no faces");
    assert_mentions(&e, &["no_faces.npz", "faces"]);

    let path = dir.path().join("no_fps.npz");
    let (name, shape, values) = vertices(false);
    write_npz(
        &path,
        &[
            (&name, shape, values),
            ("faces", vec![12, 3], faces.clone()),
        ],
    );
    let e = load_motion(&path, &LoadOptions::default()).expect_err("no fps");
    assert_mentions(&e, &["no_fps.npz", "fps"]);

    let path = dir.path().join("nan.npz");
    let (name, shape, values) = vertices(true);
    write_npz(
        &path,
        &[
            (&name, shape, values),
            ("faces", vec![12, 3], faces),
            ("fps", vec![], vec![20.0]),
        ],
    );
    let e = load_motion(&path, &LoadOptions::default()).expect_err("NaN vertex");
    assert_mentions(
        &e,
        &["nan.npz", "vertices", "non-finite", "frame 0", "index 1"],
    );
}
