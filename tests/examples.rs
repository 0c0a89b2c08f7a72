//! The example motions of `examples/motions/`: regenerating them gives the
//! committed bytes, and scoring them gives what their names promise.

use humos_core::{Protocol, SequenceResult, evaluate};
use humos_io::{LoadOptions, load_motion};
use humos_tests::assert_close;
use humos_tests::example_motions::{
    FLOAT_HEIGHT_M, FRAMES, SINK_DEPTH_M, examples, motions_dir, vertex_npz_bytes,
};

const REGENERATE: &str = "regenerate with `cargo run -p humos-tests --bin make_examples`";

#[test]
fn committed_examples_load_to_the_generated_arrays() {
    let (body, examples) = examples();
    for example in &examples {
        let path = motions_dir().join(example.file);
        let loaded = load_motion(&path, &LoadOptions::default())
            .unwrap_or_else(|e| panic!("{e:#}; {REGENERATE}"));
        let motion = loaded.motion;
        let what = example.file;
        assert_eq!(
            motion.positions(),
            &example.track.positions[..],
            "{what}: vertices; {REGENERATE}"
        );
        assert_eq!(motion.faces(), &body.faces[..], "{what}: faces");
        assert_eq!(motion.fps(), example.track.fps, "{what}: fps");
        let joints = motion.joints().expect("joints");
        assert_eq!(
            joints.positions(),
            &example.track.joints[..],
            "{what}: joints"
        );
        assert_eq!(
            joints.names().expect("names"),
            &body.joint_names[..],
            "{what}: joint names"
        );
        let segmentation = motion.segmentation().expect("parts");
        for (f, &label) in body.labels.iter().enumerate() {
            assert_eq!(
                segmentation.face_part(f).map(|p| p.index()),
                Some(usize::from(label))
            );
        }
    }
}

#[test]
fn regenerating_the_examples_gives_identical_bytes() {
    let (body, examples) = examples();
    for example in &examples {
        let path = motions_dir().join(example.file);
        let committed = std::fs::read(&path)
            .unwrap_or_else(|e| panic!("{}: {e}; {REGENERATE}", path.display()));
        let fresh = vertex_npz_bytes(&body, &example.track).expect("writes to memory");
        assert!(
            committed == fresh,
            "{}: bytes differ; {REGENERATE}",
            example.file
        );
        assert!(
            fresh.len() < 300_000,
            "{}: {} bytes",
            example.file,
            fresh.len()
        );
    }
}

fn score(file: &str, protocol: &Protocol) -> SequenceResult {
    let loaded = load_motion(&motions_dir().join(file), &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{e:#}"));
    assert_eq!(loaded.motion.frame_count(), FRAMES);
    evaluate(&loaded.motion, protocol).expect("evaluates")
}

#[test]
fn the_examples_score_as_their_names_say() {
    for protocol in [Protocol::humos(), Protocol::exact()] {
        let name = protocol.name;
        let stand = score("stand.npz", &protocol).metrics;
        assert_eq!((stand.penetrate_cm, stand.float_cm), (0.0, 0.0), "{name}");
        assert_eq!(stand.skate_pct, Some(0.0), "{name}");
        assert_eq!(stand.skate_speed_cms, Some(0.0), "{name}");
        assert_eq!(stand.dyn_stability_pct, 100.0, "{name}");
        assert_eq!(stand.bos_dist_cm, None, "{name}");

        // Hovering: every frame's lowest point is 0.04 m (as f32) up.
        let float = score("float.npz", &protocol).metrics;
        assert_close("float (cm)", float.float_cm, 100.0 * FLOAT_HEIGHT_M, 1e-5);
        assert_eq!(float.penetrate_cm, 0.0, "{name}");

        let sink = score("sink.npz", &protocol).metrics;
        assert_close(
            "penetrate (cm)",
            sink.penetrate_cm,
            100.0 * SINK_DEPTH_M,
            1e-5,
        );
        assert_eq!(sink.float_cm, 0.0, "{name}");

        // Only the toes can be in foot contact (the ankles are 7.8 cm up), so
        // at most half the entries skate; the sliding toes always move.
        let slide = score("slide.npz", &protocol).metrics;
        let pct = slide.skate_pct.expect("feet");
        assert!(pct > 40.0 && pct <= 50.0, "{name}: slide skate {pct} %");
        assert!(slide.skate_speed_cms.expect("feet") > 0.0, "{name}");
        assert_eq!((slide.penetrate_cm, slide.float_cm), (0.0, 0.0), "{name}");
    }
}
