//! The table metrics (METRICS.md 7) on sequences built so that every
//! expected number is a hand count: heights and foot positions are whole
//! multiples of powers of two (exact in f32) unless said otherwise.

use humos_core::metrics::{GroundStats, StabilityStats};
use humos_core::support::HullDistance;
use humos_core::{Protocol, SequenceResult, Warning, evaluate};
use humos_tests::assert_close;
use humos_tests::bodies::{
    ANKLE_Z_M, Body, TOE_Z_M, Track, heights, humanoid, sliding_feet, static_track,
};

fn both(motion: &humos_core::Motion) -> Vec<SequenceResult> {
    [Protocol::humos(), Protocol::exact()]
        .iter()
        .map(|p| evaluate(motion, p).expect("evaluates"))
        .collect()
}

#[test]
fn penetrate_and_float_skip_frames_inside_the_five_millimetre_band() {
    // z_min = -0.02 in 3 frames, -0.004 in 2 (inside the band), +0.03 in 5.
    let dz = [
        -0.02, 0.03, -0.004, 0.03, -0.02, 0.03, -0.004, 0.03, -0.02, 0.03,
    ];
    let body = humanoid();
    let motion = body.motion(&heights(&body, 20.0, &dz));
    for result in both(&motion) {
        // The feet stand at z = 0, so z_min is the offset as stored in f32.
        let zmin: Vec<f64> = dz.iter().map(|&z| f64::from(z as f32)).collect();
        assert_eq!(result.series.zmin_m, zmin);
        let g = result.stats.ground;
        assert_eq!(
            (g.frames, g.penetrating_frames, g.floating_frames),
            (10, 3, 5)
        );
        assert_close("penetrate (cm)", result.metrics.penetrate_cm, 2.0, 1e-6);
        assert_close("float (cm)", result.metrics.float_cm, 3.0, 1e-6);
    }
}

#[test]
fn band_edges_penetrate_strictly_below_minus_band_and_float_from_plus_band() {
    // In float64: -band is inside the band, +band floats.
    let stats =
        GroundStats::from_zmin(&[-0.005, 0.005, -0.0050001, 0.0049999, -0.004, 0.02], 0.005);
    assert_eq!((stats.penetrating_frames, stats.floating_frames), (1, 2));
    assert_close("penetrate (cm)", stats.penetrate_cm(), 0.50001, 1e-12);
    assert_close("float (cm)", stats.float_cm(), 1.25, 1e-12);
    assert_eq!(GroundStats::from_zmin(&[0.0, 0.001], 0.005).float_cm(), 0.0);

    // Through the pipeline with a band of 2^-7 m, exact in f32.
    let band = 1.0 / 128.0;
    let tick = 1.0 / 4096.0;
    let dz = [
        -band,
        band,
        -band - tick,
        band - tick,
        0.0,
        -band + tick,
        band + tick,
    ];
    let body = humanoid();
    let motion = body.motion(&heights(&body, 20.0, &dz));
    let protocol = Protocol {
        ground_band_m: band,
        ..Protocol::exact()
    };
    let result = evaluate(&motion, &protocol).expect("evaluates");
    let g = result.stats.ground;
    assert_eq!((g.penetrating_frames, g.floating_frames), (1, 2));
    assert_eq!(result.metrics.penetrate_cm, 100.0 * (band + tick));
    assert_eq!(result.metrics.float_cm, 100.0 * (2.0 * band + tick) / 2.0);
}

/// Replaces the joints of a track: `joints[t]` = the four foot points.
fn with_joints(mut track: Track, joints: &[[[f64; 3]; 4]]) -> Track {
    assert_eq!(joints.len(), track.frames);
    track.joints = joints
        .iter()
        .flatten()
        .flatten()
        .map(|&x| x as f32)
        .collect();
    track
}

#[test]
fn skate_counts_sliding_contact_entries_and_averages_speed_over_all_entries() {
    let body = humanoid();
    let s = 1.0 / 128.0; // 2^-7 m
    let (x0, y) = (0.09375, 0.125);
    let ankle_l = [0.0, y, ANKLE_Z_M];
    let ankle_r = [0.0, -y, ANKLE_Z_M];
    // Left toe: slides s per frame except 2 -> 3, lifted to 2^-6 m in frame 4.
    let left_x = [0.0, 1.0, 2.0, 2.0, 3.0, 4.0];
    // Right toe: slides (3, 4) * 2^-8 m (5 * 2^-8 m) in 0 -> 1, then only
    // moves vertically (dipping to 2^-8 m in frame 2, still in contact).
    let joints: Vec<[[f64; 3]; 4]> = (0..6)
        .map(|t| {
            let left_z = if t == 4 { 2.0 * s } else { TOE_Z_M };
            let right = if t == 0 {
                [x0, -y]
            } else {
                [x0 + 3.0 * s / 2.0, -y + 2.0 * s]
            };
            let right_z = if t == 2 { s / 2.0 } else { TOE_Z_M };
            [
                ankle_l,
                [x0 + left_x[t] * s, y, left_z],
                ankle_r,
                [right[0], right[1], right_z],
            ]
        })
        .collect();
    let motion = body.motion(&with_joints(static_track(&body, 6, 20.0), &joints));
    // Contact per (pair, point): ankles never (z = 0.078 m); the left toe in
    // pairs 0-1, 1-2, 2-3 (both frames below 0.015 m), not 3-4 or 4-5 (frame 4
    // is at 0.015625 m); the right toe in every pair.
    let contact = [
        [false, true, false, true],
        [false, true, false, true],
        [false, true, false, true],
        [false, false, false, true],
        [false, false, false, true],
    ];
    let displacement = [
        [0.0, s, 0.0, 5.0 * s / 2.0],
        [0.0, s, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0],
        [0.0, s, 0.0, 0.0],
        [0.0, s, 0.0, 0.0],
    ];
    // Skating: left toe 0-1 and 1-2, right toe 0-1: 3 of 20 entries. Speed:
    // (s + s + 2.5 s) x 20 fps / 20 entries, in cm/s.
    let want_pct = 15.0;
    let want_speed = 4.5 * s * 20.0 / 20.0 * 100.0;
    let dyadic_threshold = Protocol {
        foot_contact_height_m: 2.0 * s, // frame 4 sits exactly on it: not below
        ..Protocol::exact()
    };
    for protocol in [Protocol::humos(), Protocol::exact(), dyadic_threshold] {
        let result = evaluate(&motion, &protocol).expect("evaluates");
        let steps = &result.series.foot_steps;
        assert_eq!(steps.len(), 5);
        for (pair, points) in steps.iter().enumerate() {
            for (k, step) in points.iter().enumerate() {
                assert_eq!(step.in_contact, contact[pair][k], "pair {pair} point {k}");
                assert_eq!(
                    step.displacement_m, displacement[pair][k],
                    "pair {pair} point {k}"
                );
            }
        }
        let skate = result.stats.skate.expect("foot points");
        assert_eq!((skate.entries, skate.skating_entries), (20, 3));
        assert_eq!(result.metrics.skate_pct, Some(want_pct));
        assert_close(
            "skate speed (cm/s)",
            result.metrics.skate_speed_cms.expect("foot points"),
            want_speed,
            1e-12,
        );
    }
}

#[test]
fn sliding_feet_skate_by_hand() {
    let body = humanoid();
    // Left foot slides 2^-7 m a frame at 20 fps, the right one stands: the
    // left toe skates in all 10 pairs, the right toe is in contact but still,
    // the ankles are never in contact. 10 of 40 entries; mean speed
    // 10 x 2^-7 m x 20 fps / 40 entries = 3.90625 cm/s.
    let s = 1.0 / 128.0;
    let motion = body.motion(&sliding_feet(&body, 11, 20.0, |t| t as f64 * s, |_| 0.0));
    for result in both(&motion) {
        assert_eq!(result.metrics.skate_pct, Some(25.0));
        assert_close(
            "skate speed (cm/s)",
            result.metrics.skate_speed_cms.expect("foot points"),
            3.90625,
            1e-12,
        );
        // The sliding foot stays in contact (2^-7 m a frame < 0.02 m): stable.
        assert_eq!(result.metrics.dyn_stability_pct, 100.0);
    }

    // The same speed at 60 fps (2^-9 m a frame): humos keeps every third
    // frame (3 x 2^-9 m a pair at 20 fps), exact evaluates all 30 pairs;
    // either way the toe slides at 2^-9 x 60 = 0.1171875 m/s.
    let motion = body.motion(&sliding_feet(
        &body,
        31,
        60.0,
        |t| t as f64 * s / 4.0,
        |_| 0.0,
    ));
    for (result, entries) in both(&motion).iter().zip([40, 120]) {
        assert_eq!(result.stats.skate.expect("feet").entries, entries);
        assert_eq!(result.metrics.skate_pct, Some(25.0));
        assert_close(
            "skate speed (cm/s)",
            result.metrics.skate_speed_cms.expect("foot points"),
            11.71875 / 4.0,
            1e-12,
        );
    }
}

#[test]
fn a_jump_without_contact_is_unstable_and_has_no_bos_distance() {
    // Five frames standing, then the body 0.125 m up for five frames. Frame 4
    // has no contact (its vertices move 0.125 m to frame 5), frames 5-9 are
    // above 0.05 m: no hull, unstable. Frames 0-3 stand still on their feet
    // (ZMP = projected CoM, inside). Nothing is ever outside a hull.
    let body = humanoid();
    let dz = [0.0, 0.0, 0.0, 0.0, 0.0, 0.125, 0.125, 0.125, 0.125, 0.125];
    let motion = body.motion(&heights(&body, 20.0, &dz));
    for result in both(&motion) {
        let has_hull: Vec<bool> = result.series.hulls.iter().map(Option::is_some).collect();
        assert_eq!(
            has_hull,
            [
                true, true, true, true, false, false, false, false, false, false
            ]
        );
        assert_eq!(result.metrics.dyn_stability_pct, 40.0);
        assert_eq!(result.metrics.bos_dist_cm, None);
        assert_eq!(result.metrics.float_cm, 12.5);
        assert_eq!(result.metrics.penetrate_cm, 0.0);
    }
}

#[test]
fn stability_counts_strictly_inside_and_bos_dist_averages_frames_outside() {
    let d = |signed_m: f64| HullDistance {
        signed_m,
        outside_m: signed_m.max(0.0),
    };
    let stats = StabilityStats::from_distances(&[
        d(-0.1),
        d(0.02),
        d(0.04),
        HullDistance::NO_HULL,
        d(0.0), // on the boundary: neither stable nor outside
    ]);
    assert_eq!(stats.dyn_stability_pct(), 20.0);
    assert_close(
        "BoS dist (cm)",
        stats.bos_dist_cm().expect("outside"),
        3.0,
        1e-12,
    );
    assert_eq!(
        StabilityStats::from_distances(&[d(-0.1), d(0.0)]).bos_dist_cm(),
        None
    );
}

#[test]
fn a_body_without_foot_points_has_no_skate() {
    let body = humanoid();
    let bare = Body {
        joints: Vec::new(),
        joint_names: Vec::new(),
        joint_parts: Vec::new(),
        ..body
    };
    let motion = bare.motion(&static_track(&bare, 5, 20.0));
    for result in both(&motion) {
        assert_eq!(result.metrics.skate_pct, None);
        assert_eq!(result.metrics.skate_speed_cms, None);
        assert!(result.warnings.contains(&Warning::NoFootPoints));
        assert_eq!(result.metrics.dyn_stability_pct, 100.0);
    }
}
