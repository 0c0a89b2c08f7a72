//! The reference vectors (`../shared/data/reference/`): two synthetic
//! sequences with the table metrics of both protocols from an independent
//! float64 implementation of METRICS.md.

use humos_core::{Protocol, evaluate};
use humos_io::{LoadOptions, load_motion};
use humos_tests::{assert_close, shared_data};

fn check(file: &str, protocol: &str) {
    let expected: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(shared_data("reference/expected.json")).expect("expected.json"),
    )
    .expect("valid JSON");
    let want = &expected[file][protocol];
    let loaded = load_motion(
        &shared_data(&format!("reference/{file}")),
        &LoadOptions::default(),
    )
    .expect("reference file loads");
    let protocol = Protocol::from_name(protocol).expect("preset");
    let result = evaluate(&loaded.motion, &protocol).expect("evaluates");
    let m = result.metrics;
    let got = [
        ("penetrate_cm", Some(m.penetrate_cm)),
        ("float_cm", Some(m.float_cm)),
        ("skate_pct", m.skate_pct),
        ("skate_speed_cms", m.skate_speed_cms),
        ("dyn_stability_pct", Some(m.dyn_stability_pct)),
        ("bos_dist_cm", m.bos_dist_cm),
    ];
    for (key, value) in got {
        let target = want[key].as_f64().expect("number");
        let value = value.unwrap_or(f64::NAN);
        eprintln!("{file} {} {key}: {value} (want {target})", protocol.name);
        // The data README asks for about 1e-3 (float32 inputs) and allows
        // dynamic stability one frame off where a ZMP sits on a hull edge; we
        // agree to 1e-8 and to the frame, so hold that.
        let tol = if key == "dyn_stability_pct" {
            0.0
        } else {
            1e-8
        };
        assert_close(
            &format!("{file} {} {key}", protocol.name),
            value,
            target,
            tol,
        );
    }
}

#[test]
fn bounce_humos() {
    check("ref_bounce.npz", "humos");
}

#[test]
fn bounce_exact() {
    check("ref_bounce.npz", "exact");
}

#[test]
fn shuffle_humos() {
    check("ref_shuffle.npz", "humos");
}

#[test]
fn shuffle_exact() {
    check("ref_shuffle.npz", "exact");
}
