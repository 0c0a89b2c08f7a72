//! The open default body (issue: BVH and the default body): shapes, volume
//! and mass, the segmentation, the baked asset's reproducibility, and the
//! bundled CMU BVH clips retargeted onto it and scored.

use humos_core::body::BodyShape;
use humos_core::mass::MassModel;
use humos_core::volume::CapFan;
use humos_core::{Part, Protocol, evaluate};
use humos_io::{LoadOptions, default_body, load_motion};
use humos_tests::shared_data;

fn shape(gender: f64, muscle: f64, weight: f64, height: f64) -> BodyShape {
    BodyShape {
        gender,
        muscle,
        weight,
        height,
    }
}

fn volume_m3(s: &BodyShape) -> f64 {
    let body = default_body::shaped(s).expect("shape in range");
    let seg = default_body::segmentation().expect("asset");
    MassModel::new(&body.vertices, &seg, CapFan::Complete, 72.4)
        .expect("non-zero volume")
        .body_volume_m3()
}

#[test]
fn volume_grows_with_height_and_weight_and_mass_stays_the_protocols() {
    let short_light = volume_m3(&shape(0.0, 0.5, 0.0, 0.0));
    let average = volume_m3(&BodyShape::default());
    let tall_heavy = volume_m3(&shape(1.0, 0.5, 1.0, 1.0));
    assert!(
        tall_heavy > average && average > short_light,
        "{short_light} {average} {tall_heavy}"
    );
    // The MakeHuman average young adult is slim: about 55 litres at 1.66 m.
    assert!(
        (0.045..0.09).contains(&average),
        "average body volume {average} m^3"
    );
    let body = default_body::rest_motion(&BodyShape::default(), 3, 20.0).expect("body");
    let result = evaluate(&body, &Protocol::humos()).expect("scores");
    assert!(result.metrics.penetrate_cm == 0.0 && result.metrics.float_cm == 0.0);
    let seg = default_body::segmentation().expect("asset");
    let mass =
        MassModel::new(body.frame(0), &seg, CapFan::OmitClosingTriangle, 72.4).expect("mass");
    assert_eq!(mass.mass_kg(), 72.4);
    assert!((mass.vertex_mass_kg().iter().sum::<f64>() - 72.4).abs() < 1e-9);
}

#[test]
fn height_increases_with_the_height_parameter() {
    let h: Vec<f64> = [0.0, 0.5, 1.0]
        .iter()
        .map(|&h| {
            default_body::shaped(&shape(0.5, 0.5, 0.5, h))
                .expect("in range")
                .height_m()
        })
        .collect();
    assert!(h[0] < h[1] && h[1] < h[2], "{h:?}");
    assert!((1.55..1.75).contains(&h[1]), "average height {} m", h[1]);
}

#[test]
fn corner_shapes_build_and_out_of_range_is_an_error() {
    for s in [
        shape(0.0, 0.0, 0.0, 0.0),
        shape(1.0, 1.0, 1.0, 1.0),
        shape(0.0, 1.0, 0.0, 1.0),
        shape(1.0, 0.0, 1.0, 0.0),
    ] {
        let body = default_body::shaped(&s).expect("in range");
        assert!(body.vertices.iter().all(|x| x.is_finite()));
    }
    let err = default_body::shaped(&shape(0.5, 1.2, 0.5, 0.5)).expect_err("muscle 1.2");
    assert!(err.to_string().contains("muscle = 1.2"), "{err}");
    assert!(default_body::shaped(&shape(f64::NAN, 0.5, 0.5, 0.5)).is_err());
}

#[test]
fn segmentation_covers_the_ten_parts_and_the_rig_has_the_cmu_feet() {
    let seg = default_body::segmentation().expect("asset");
    assert!(seg.empty_parts().is_empty(), "{:?}", seg.empty_parts());
    assert_eq!(seg.unassigned_faces(), 0);
    let body = default_body::default_body().expect("asset");
    assert_eq!(seg.face_count(), body.faces().len());
    let motion = default_body::rest_motion(&BodyShape::default(), 1, 20.0).expect("body");
    let feet = motion.foot_points().expect("CMU foot joints");
    let names = motion.joints().and_then(|j| j.names()).expect("names");
    let feet: Vec<&str> = feet.0.iter().map(|&j| names[j].as_str()).collect();
    assert_eq!(
        feet,
        ["LeftFoot", "LeftToeBase", "RightFoot", "RightToeBase"]
    );
    // Left is +x, the body faces -y: the left thigh's vertices have x > 0.
    let thigh = &seg.part(Part::LeftThigh).vertices;
    let mean_x: f64 = thigh
        .iter()
        .map(|&v| f64::from(motion.frame(0)[v as usize * 3]))
        .sum::<f64>()
        / thigh.len() as f64;
    assert!(mean_x > 0.05, "{mean_x}");
}

#[test]
fn the_rig_t_pose_puts_the_arms_level() {
    let body = default_body::shaped(&BodyShape::default()).expect("body");
    let names = body.rig.skeleton().names();
    for (bone, side) in [("LeftArm", 1.0), ("RightArm", -1.0), ("LeftForeArm", 1.0)] {
        let j = names.iter().position(|n| n == bone).expect("bone");
        let along = body.tpose_world[j].matrix3 * glam::DVec3::Y;
        assert!(along.x * side > 0.98, "{bone} points {along} in the T-pose");
    }
}

#[test]
fn the_baked_asset_equals_a_rebuild_from_the_source() {
    let source = shared_data("anny");
    assert!(
        source.join("base.obj").exists(),
        "{} is missing: the tests read ../shared beside the repository",
        source.display()
    );
    let rebuilt = default_body::bake::bake(&source).expect("bake");
    let committed = default_body::parse_asset(default_body::ASSET).expect("committed asset");
    let rebuilt = default_body::parse_asset(&rebuilt).expect("rebuilt asset");
    assert_eq!(committed.base_vertices(), rebuilt.base_vertices());
    assert_eq!(committed.faces(), rebuilt.faces());
    assert_eq!(committed.bones(), rebuilt.bones());
    assert_eq!(committed.weights(), rebuilt.weights());
    assert_eq!(committed.targets(), rebuilt.targets());
    assert!(
        default_body::ASSET.len() < 8_000_000,
        "{} bytes",
        default_body::ASSET.len()
    );
}

fn clips() -> Vec<std::path::PathBuf> {
    let dir = shared_data("bvh");
    let mut clips: Vec<_> = std::fs::read_dir(&dir)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    clips.retain(|p: &std::path::PathBuf| p.extension().is_some_and(|e| e == "bvh"));
    clips.sort();
    clips
}

fn humos_options(s: BodyShape) -> LoadOptions {
    LoadOptions {
        body_shape: s,
        eval_fps: Protocol::humos().eval_fps,
        ..LoadOptions::default()
    }
}

#[test]
fn every_bundled_bvh_clip_loads_and_scores() {
    let clips = clips();
    assert_eq!(clips.len(), 5, "the five CMU clips of ../shared/data/bvh");
    for clip in clips {
        let loaded = load_motion(&clip, &humos_options(BodyShape::default()))
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(loaded.motion.foot_points().is_some());
        let r = evaluate(&loaded.motion, &Protocol::humos()).expect("scores");
        let m = r.metrics;
        for v in [m.penetrate_cm, m.float_cm, m.dyn_stability_pct] {
            assert!(v.is_finite(), "{}: {m:?}", clip.display());
        }
        assert!(m.penetrate_cm < 3.0, "{}: {m:?}", clip.display());
    }
}

#[test]
fn the_walk_keeps_its_feet_on_the_ground() {
    let walk = shared_data("bvh/cmu_07_01_walk.bvh");
    assert!(
        walk.exists(),
        "{} is missing: the tests read ../shared beside the repository",
        walk.display()
    );
    for s in [
        BodyShape::default(),
        shape(0.0, 0.5, 0.0, 0.0),
        shape(1.0, 0.5, 1.0, 1.0),
    ] {
        let motion = load_motion(&walk, &humos_options(s)).expect("walk").motion;
        let z_min: Vec<f32> = (0..motion.frame_count())
            .map(|t| {
                motion
                    .frame(t)
                    .chunks_exact(3)
                    .map(|p| p[2])
                    .fold(f32::INFINITY, f32::min)
            })
            .collect();
        let lo = z_min.iter().copied().fold(f32::INFINITY, f32::min);
        let hi = z_min.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        assert!(
            lo > -0.03 && hi < 0.05,
            "{s:?}: per-frame z_min in [{lo}, {hi}] m"
        );
        let m = evaluate(&motion, &Protocol::humos())
            .expect("scores")
            .metrics;
        assert!(m.float_cm < 3.0 && m.penetrate_cm < 3.0, "{s:?}: {m:?}");
        // The foot points are the soles under ankle and toe base, so a real
        // walk registers contact, and some sliding (7.7 % at the average shape).
        assert!(
            m.skate_pct.is_some_and(|p| (1.0..30.0).contains(&p)),
            "{m:?}"
        );
        assert!((5.0..=95.0).contains(&m.dyn_stability_pct), "{s:?}: {m:?}");
    }
}

#[test]
fn a_jump_floats_in_its_flight_frames() {
    let jump = shared_data("bvh/cmu_16_07_jump.bvh");
    assert!(
        jump.exists(),
        "{} is missing: the tests read ../shared beside the repository",
        jump.display()
    );
    let motion = load_motion(&jump, &humos_options(BodyShape::default()))
        .expect("jump")
        .motion;
    let z_min: Vec<f32> = (0..motion.frame_count())
        .map(|t| {
            motion
                .frame(t)
                .chunks_exact(3)
                .map(|p| p[2])
                .fold(f32::INFINITY, f32::min)
        })
        .collect();
    let airborne = z_min.iter().filter(|&&z| z > 0.15).count();
    assert!(
        airborne >= 3,
        "flight frames above 15 cm: {airborne} ({z_min:?})"
    );
    let m = evaluate(&motion, &Protocol::humos())
        .expect("scores")
        .metrics;
    assert!(m.float_cm > 3.0, "{m:?}");
}
