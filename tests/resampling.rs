//! Bringing a motion to the evaluation rate (METRICS.md 0): protocol `humos`
//! evaluates at 20 fps, keeping every k-th frame of a k x 20 fps source and
//! interpolating positions linearly otherwise; `exact` keeps the source rate.

use humos_core::resample::resample;
use humos_core::{Protocol, evaluate};
use humos_tests::bodies::{Track, humanoid, shifted, static_track};

/// The humanoid moving along x by `t * 2^-8` m and up by `t^2 * 2^-12` m
/// in source frame t (a curve, so interpolation is visibly linear).
fn drifting(frames: usize, fps: f64) -> Track {
    let body = humanoid();
    body.track(frames, fps, |t, _, p| {
        let t = t as f64;
        shifted(p, [t / 256.0, 0.0, t * t / 4096.0])
    })
}

#[test]
fn humos_keeps_every_third_frame_of_a_60_fps_source() {
    let body = humanoid();
    for source_frames in [61, 62, 63, 64] {
        let track = drifting(source_frames, 60.0);
        let motion = body.motion(&track);
        let want_frames = (source_frames - 1) / 3 + 1;
        let resampled = resample(&motion, 20.0);
        assert_eq!(resampled.frame_count(), want_frames, "T = {source_frames}");
        assert_eq!(resampled.fps(), 20.0);
        for i in 0..want_frames {
            assert_eq!(resampled.frame(i), motion.frame(3 * i), "frame {i}");
            let joints = resampled.joints().expect("joints");
            assert_eq!(
                joints.frame(i),
                motion.joints().expect("joints").frame(3 * i)
            );
        }

        let result = evaluate(&motion, &Protocol::humos()).expect("evaluates");
        assert_eq!(
            (result.frames, result.fps, result.source_fps),
            (want_frames, 20.0, 60.0)
        );
        // The feet stand at z = 0, so z_min is the offset of source frame 3i.
        let zmin: Vec<f64> = (0..want_frames)
            .map(|i| (3 * i * 3 * i) as f64 / 4096.0)
            .collect();
        assert_eq!(result.series.zmin_m, zmin);

        let exact = evaluate(&motion, &Protocol::exact()).expect("evaluates");
        assert_eq!((exact.frames, exact.fps), (source_frames, 60.0));
    }
}

#[test]
fn humos_interpolates_a_30_fps_source_linearly() {
    let body = humanoid();
    // 3 s at 30 fps (91 frames) -> 61 frames; 30 frames -> floor(29 / 1.5) + 1 = 20.
    for (source_frames, want_frames) in [(91, 61), (31, 21), (30, 20)] {
        let motion = body.motion(&drifting(source_frames, 30.0));
        let resampled = resample(&motion, 20.0);
        assert_eq!(resampled.frame_count(), want_frames);
        let result = evaluate(&motion, &Protocol::humos()).expect("evaluates");
        assert_eq!(result.frames, want_frames);
    }
    let motion = body.motion(&drifting(31, 30.0));
    let resampled = resample(&motion, 20.0);
    let v0 = [0, 1, 2].map(|k| f64::from(body.positions[k]));
    let position = |frame: &[f32]| [0, 1, 2].map(|k| f64::from(frame[k]));
    // Output frame 1 is at source time 1.5: halfway between source frames 1
    // and 2, i.e. x + 1.5 * 2^-8 and z + (1 + 4) / 2 * 2^-12 (not 1.5^2).
    assert_eq!(
        position(resampled.frame(1)),
        [v0[0] + 1.5 / 256.0, v0[1], v0[2] + 2.5 / 4096.0]
    );
    // Output frame 2 is source frame 3.
    assert_eq!(resampled.frame(2), motion.frame(3));
    // Joints are interpolated the same way (the left toe base, joint 1).
    let joint = resampled.joints().expect("joints").position(1, 1);
    let rest = [0.09375, 0.125, 0.0078125];
    assert_eq!(
        joint.to_array(),
        [rest[0] + 1.5 / 256.0, rest[1], rest[2] + 2.5 / 4096.0]
    );
    // The pipeline sees the interpolated heights.
    let result = evaluate(&motion, &Protocol::humos()).expect("evaluates");
    assert_eq!(result.series.zmin_m[1], 2.5 / 4096.0);
    assert_eq!(result.series.zmin_m[2], 9.0 / 4096.0);

    // 25 fps: output frame 1 is at source time 1.25, 3/4 of frame 1 and 1/4
    // of frame 2: z offset (0.75 * 1 + 0.25 * 4) * 2^-12.
    let motion = body.motion(&drifting(26, 25.0));
    let resampled = resample(&motion, 20.0);
    assert_eq!(resampled.frame_count(), 21);
    assert_eq!(
        position(resampled.frame(1)),
        [v0[0] + 1.25 / 256.0, v0[1], v0[2] + 1.75 / 4096.0]
    );
}

#[test]
fn resampling_does_not_change_the_metrics_of_a_static_body() {
    let body = humanoid();
    let reference = evaluate(
        &body.motion(&static_track(&body, 61, 20.0)),
        &Protocol::humos(),
    )
    .expect("evaluates");
    let m = reference.metrics;
    assert_eq!(
        (m.penetrate_cm, m.float_cm, m.skate_pct, m.skate_speed_cms),
        (0.0, 0.0, Some(0.0), Some(0.0))
    );
    assert_eq!((m.dyn_stability_pct, m.bos_dist_cm), (100.0, None));
    // Three seconds at each rate: 61 frames at 20 fps.
    for (fps, frames) in [(25.0, 76), (30.0, 91), (60.0, 181), (120.0, 361)] {
        let result = evaluate(
            &body.motion(&static_track(&body, frames, fps)),
            &Protocol::humos(),
        )
        .expect("evaluates");
        assert_eq!(result.frames, 61, "{fps} fps");
        let got = result.metrics;
        assert_eq!(
            (
                got.penetrate_cm,
                got.float_cm,
                got.skate_pct,
                got.skate_speed_cms
            ),
            (m.penetrate_cm, m.float_cm, m.skate_pct, m.skate_speed_cms),
            "{fps} fps"
        );
        assert_eq!((got.dyn_stability_pct, got.bos_dist_cm), (100.0, None));
        let (a, b) = (got.l_dyn.expect("l_dyn"), m.l_dyn.expect("l_dyn"));
        assert!(
            (a - b).abs() <= 1e-12 * b.abs(),
            "{fps} fps: L_dyn {a} vs {b}"
        );
        assert_eq!(result.series.zmp_m, reference.series.zmp_m, "{fps} fps");
    }
}
