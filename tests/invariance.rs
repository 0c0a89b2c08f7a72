//! Invariances: a rotation about the vertical axis, a translation in the
//! ground plane and the thread count change no table metric.
//!
//! The motion is [`swaying`]: penetrating and floating frames, a sliding
//! foot, a ZMP in and out of the base of support. A first test checks that no
//! frame of it sits within rounding distance of a threshold (hull edge,
//! contact displacement), so that the discrete metrics (skate %, dynamic
//! stability) must come out identical.
//!
//! Tolerances:
//! - 90-degree rotations permute and negate coordinates exactly: 1e-12.
//! - Other angles round every rotated coordinate to f32 (about 4e-9 m), which
//!   moves second differences and so the ZMP by about 1e-7 m: 1e-6 relative.
//!   The pressure sample (face + barycentrics) is fixed, since the default
//!   draw depends on face areas, which rounding perturbs.
//! - Translations are by multiples of 2^-10 m below 4 m, and the motion's
//!   coordinates lie on the 2^-20 m grid, so translated positions are exact:
//!   1e-9, except L_dyn (1e-4): the CoP's denominator has the authors' +1e-6,
//!   which pulls it toward the world origin (see humos-core `pressure.rs`).

use std::sync::LazyLock;

use humos_core::sampling::{SurfaceSample, sample_surface};
use humos_core::{Evaluator, Protocol, SequenceResult, TableMetrics, evaluate};
use humos_tests::assert_rel_close;
use humos_tests::bodies::{Body, Track, humanoid, swaying};
use proptest::prelude::*;

const FRAMES: usize = 40;
const FPS: f64 = 20.0;

struct Base {
    body: Body,
    track: Track,
    samples: Vec<SurfaceSample>,
    /// Per protocol (humos, exact): with the default pressure draw, and with
    /// the fixed `samples`.
    default_draw: Vec<SequenceResult>,
    fixed_draw: Vec<SequenceResult>,
}

const NAMES: [&str; 2] = ["humos", "exact"];

fn protocols() -> [Protocol; 2] {
    [Protocol::humos(), Protocol::exact()]
}

static BASE: LazyLock<Base> = LazyLock::new(|| {
    let body = humanoid();
    let track = swaying(&body, FRAMES, FPS, 0.0);
    let motion = body.motion(&track);
    let p = Protocol::humos();
    let samples = sample_surface(motion.frame(0), motion.faces(), p.pressure_points, 99)
        .expect("the humanoid has area");
    let default_draw = protocols()
        .iter()
        .map(|p| evaluate(&motion, p).expect("evaluates"))
        .collect();
    let fixed_draw = protocols()
        .into_iter()
        .map(|p| {
            Evaluator::new(p)
                .expect("valid protocol")
                .with_pressure_samples(samples.clone())
                .evaluate(&motion)
                .expect("evaluates")
        })
        .collect();
    Base {
        body,
        track,
        samples,
        default_draw,
        fixed_draw,
    }
});

/// The track with `f` applied to every vertex and joint position.
fn mapped(track: &Track, f: impl Fn([f32; 3]) -> [f32; 3]) -> Track {
    let map = |flat: &[f32]| -> Vec<f32> {
        flat.chunks_exact(3)
            .flat_map(|p| f([p[0], p[1], p[2]]))
            .collect()
    };
    Track {
        positions: map(&track.positions),
        joints: map(&track.joints),
        ..track.clone()
    }
}

fn rotated(track: &Track, angle: f64) -> Track {
    let (sin, cos) = angle.sin_cos();
    mapped(track, |[x, y, z]| {
        let (x, y) = (f64::from(x), f64::from(y));
        [(cos * x - sin * y) as f32, (sin * x + cos * y) as f32, z]
    })
}

fn evaluate_fixed(track: &Track) -> Vec<SequenceResult> {
    let motion = BASE.body.motion(track);
    protocols()
        .into_iter()
        .map(|p| {
            Evaluator::new(p)
                .expect("valid protocol")
                .with_pressure_samples(BASE.samples.clone())
                .evaluate(&motion)
                .expect("evaluates")
        })
        .collect()
}

fn evaluate_default(track: &Track) -> Vec<SequenceResult> {
    let motion = BASE.body.motion(track);
    protocols()
        .iter()
        .map(|p| evaluate(&motion, p).expect("evaluates"))
        .collect()
}

/// Continuous metrics to `rel` (L_dyn to `l_dyn_rel`), discrete ones exactly.
#[track_caller]
fn assert_same_metrics(
    what: &str,
    got: &TableMetrics,
    want: &TableMetrics,
    rel: f64,
    l_dyn_rel: f64,
) {
    let close = |name: &str, g: f64, w: f64, rel: f64| {
        assert_rel_close(&format!("{what}: {name}"), g, w, rel, 1e-12);
    };
    close("penetrate", got.penetrate_cm, want.penetrate_cm, rel);
    close("float", got.float_cm, want.float_cm, rel);
    assert_eq!(got.skate_pct, want.skate_pct, "{what}: skate %");
    close(
        "skate speed",
        got.skate_speed_cms.expect("feet"),
        want.skate_speed_cms.expect("feet"),
        rel,
    );
    assert_eq!(
        got.dyn_stability_pct, want.dyn_stability_pct,
        "{what}: dyn. stability"
    );
    close(
        "BoS dist",
        got.bos_dist_cm.expect("outside"),
        want.bos_dist_cm.expect("outside"),
        rel,
    );
    close(
        "L_dyn",
        got.l_dyn.expect("l_dyn"),
        want.l_dyn.expect("l_dyn"),
        l_dyn_rel,
    );
}

#[test]
fn the_invariance_motion_has_every_metric_and_stays_clear_of_thresholds() {
    let base = &*BASE;
    for result in base.default_draw.iter().chain(&base.fixed_draw) {
        let m = result.metrics;
        assert!(m.penetrate_cm > 0.0 && m.float_cm > 0.0, "{m:?}");
        assert!(m.skate_pct.expect("feet") > 0.0, "{m:?}");
        assert!(
            m.dyn_stability_pct > 0.0 && m.dyn_stability_pct < 100.0,
            "{m:?}"
        );
        assert!(m.bos_dist_cm.is_some(), "{m:?}");
        for (t, d) in result.series.hull_distance.iter().enumerate() {
            assert!(result.series.hulls[t].is_some(), "frame {t} has a hull");
            assert!(
                d.signed_m.abs() > 1e-5,
                "frame {t}: ZMP {} m from an edge",
                d.signed_m
            );
        }
    }
    // No vertex moves within a micrometre of the 0.02 m contact displacement.
    let v = base.body.vertex_count();
    for t in 0..FRAMES - 1 {
        for i in 0..v {
            let a = &base.track.positions[3 * (t * v + i)..][..3];
            let b = &base.track.positions[3 * ((t + 1) * v + i)..][..3];
            let d = (0..3)
                .map(|k| (f64::from(b[k]) - f64::from(a[k])).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!((d - 0.02).abs() > 1e-6, "frame {t} vertex {i}: {d}");
        }
    }
}

#[test]
fn quarter_turns_about_z_change_no_metric() {
    let base = &*BASE;
    for quarter in 1..4 {
        let track = mapped(&base.track, |[x, y, z]| match quarter {
            1 => [-y, x, z],
            2 => [-x, -y, z],
            _ => [y, -x, z],
        });
        let results = evaluate_default(&track);
        for ((got, want), name) in results.iter().zip(&base.default_draw).zip(NAMES) {
            let what = format!("{} x 90 deg, {}", quarter, name);
            assert_same_metrics(&what, &got.metrics, &want.metrics, 1e-12, 1e-12);
        }
    }
}

#[test]
fn thread_count_changes_no_bit() {
    let body = humanoid();
    let motion = body.motion(&swaying(&body, 60, FPS, 1e-3));
    for protocol in protocols() {
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("thread pool")
                .install(|| evaluate(&motion, &protocol).expect("evaluates"))
        };
        let one = run(1);
        for threads in [2, 3] {
            assert!(run(threads) == one, "{}: {threads} threads", protocol.name);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 8,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn rotation_about_z_changes_no_metric(angle in 0.0..std::f64::consts::TAU) {
        let base = &*BASE;
        let results = evaluate_fixed(&rotated(&base.track, angle));
        for ((got, want), name) in results.iter().zip(&base.fixed_draw).zip(NAMES) {
            let what = format!("rotated {angle} rad, {}", name);
            assert_same_metrics(&what, &got.metrics, &want.metrics, 1e-6, 1e-6);
        }
    }

    #[test]
    fn translation_in_xy_changes_no_metric(i in -4096i32..=4096, j in -4096i32..=4096) {
        let base = &*BASE;
        let (dx, dy) = (i as f32 / 1024.0, j as f32 / 1024.0);
        let track = mapped(&base.track, |[x, y, z]| [x + dx, y + dy, z]);
        // The sums are exact: moving back gives the original bits.
        let back = mapped(&track, |[x, y, z]| [x - dx, y - dy, z]);
        prop_assert!(back == base.track);
        let results = evaluate_default(&track);
        for ((got, want), name) in results.iter().zip(&base.default_draw).zip(NAMES) {
            let what = format!("moved ({dx}, {dy}) m, {}", name);
            assert_same_metrics(&what, &got.metrics, &want.metrics, 1e-9, 1e-4);
        }
    }
}
