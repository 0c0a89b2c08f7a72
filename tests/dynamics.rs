//! Centre of mass (METRICS.md 3) and zero moment point (4) in closed form.
//!
//! The accelerating motions use fps = 20 and accelerations that are
//! multiples of 800 * 2^-12 m/s^2, so every position is exact in f32 and the
//! only rounding left is the pipeline's own float64 sums.

use glam::{DVec2, DVec3};
use humos_core::mass::MassModel;
use humos_core::mesh::icosphere;
use humos_core::volume::CapFan;
use humos_core::zmp::{angular_momentum_rate, second_difference, zero_moment_point};
use humos_core::{Motion, Part, Protocol, Segmentation, evaluate};
use humos_tests::bodies::{
    LOWER_LEG_RADIUS_M, REST_GRID_M, accelerating, grid_box, humanoid, shifted, snap, static_track,
    swaying,
};
use humos_tests::{assert_close, assert_rel_close, at, reference_com};

const G: f64 = 9.8;
const M: f64 = 72.4;

fn protocols() -> [Protocol; 2] {
    [Protocol::humos(), Protocol::exact()]
}

#[test]
fn symmetric_bodies_have_their_com_at_the_centre_of_symmetry() {
    // A box as one part, and cut into two mirror halves at x = 0.5: the
    // halves have equal volumes and vertex counts, so every vertex weighs the
    // same whichever half claims the shared ones.
    let (min, max) = ([0.0, -0.25, 0.5], [1.0, 0.5, 0.75]);
    let centre = DVec3::new(0.5, 0.125, 0.625);
    let (positions, faces) = grid_box(min, max, [4, 3, 2]);
    let halves: Vec<u8> = faces
        .iter()
        .map(|f| {
            let cx = f.iter().map(|&v| at(&positions, v as usize).x).sum::<f64>() / 3.0;
            if cx < 0.5 { 3 } else { 4 }
        })
        .collect();
    for labels in [vec![9u8; faces.len()], halves] {
        let segmentation =
            Segmentation::from_face_labels(&labels, &faces, positions.len() / 3).expect("labels");
        let mass = MassModel::new(&positions, &segmentation, CapFan::Complete, M).expect("mass");
        let com = mass.centre_of_mass(&positions);
        assert!((com - centre).length() < 1e-12, "box CoM {com} vs {centre}");
    }

    // An icosphere (its vertices are symmetric up to f32 rounding).
    let (positions, faces) = icosphere([0.25, -0.5, 1.0], 0.3, 2);
    let segmentation =
        Segmentation::from_face_labels(&vec![0; faces.len()], &faces, positions.len() / 3)
            .expect("labels");
    let mass = MassModel::new(&positions, &segmentation, CapFan::Complete, M).expect("mass");
    let com = mass.centre_of_mass(&positions);
    assert!(
        (com - DVec3::new(0.25, -0.5, 1.0)).length() < 1e-7,
        "icosphere CoM {com}"
    );

    // The humanoid is mirror-symmetric in x and y: its CoM is on the z axis,
    // at the height the definition gives.
    let body = humanoid();
    let want = reference_com(&body.positions, &body.faces, &body.labels);
    assert!(want.x.abs() < 1e-15 && want.y.abs() < 1e-15, "{want}");
    for fan in [CapFan::Complete, CapFan::OmitClosingTriangle] {
        let mass = MassModel::new(&body.positions, &body.segmentation(), fan, M).expect("mass");
        let com = mass.centre_of_mass(&body.positions);
        assert!((com - want).length() < 1e-12, "{fan:?}: {com} vs {want}");
        let total: f64 = mass.vertex_mass_kg().iter().sum();
        assert_rel_close("vertex masses sum to m", total, M, 1e-12, 0.0);
    }
}

#[test]
fn static_body_stands_on_its_projected_com_and_is_stable() {
    let body = humanoid();
    let want = reference_com(&body.positions, &body.faces, &body.labels);
    let motion = body.motion(&static_track(&body, 12, 20.0));
    for protocol in protocols() {
        let result = evaluate(&motion, &protocol).expect("evaluates");
        let series = &result.series;
        assert_eq!(series.zmp_m.len(), 12);
        for t in 0..12 {
            assert!(
                (series.com_m[t] - want).length() < 1e-12,
                "{}: CoM {t}",
                protocol.name
            );
            let zmp = series.zmp_m[t];
            assert!(
                (zmp - series.com_m[t].truncate()).length() < 1e-12,
                "{}: frame {t}: ZMP {zmp} vs projected CoM {}",
                protocol.name,
                series.com_m[t]
            );
            assert!(series.hull_distance[t].signed_m < 0.0, "inside the feet");
        }
        assert_eq!(result.metrics.dyn_stability_pct, 100.0);
        assert_eq!(result.metrics.bos_dist_cm, None);
        assert_eq!(result.metrics.penetrate_cm, 0.0);
        assert_eq!(result.metrics.float_cm, 0.0);
    }
}

#[test]
fn static_body_leaning_past_its_toes_is_unstable_by_the_overhang() {
    // Everything above the lower legs moved 0.25 m forward (+x), standing still.
    let body = humanoid();
    let lean = 0.25;
    let track = body.track(6, 20.0, |_, point, p| match point.part() {
        Part::LeftLowerLeg | Part::RightLowerLeg => p,
        _ => shifted(p, [lean, 0.0, 0.0]),
    });
    let com = reference_com(
        &track.positions[..body.positions.len()],
        &body.faces,
        &body.labels,
    );
    // The feet are octagons of radius r about x = 0, y = +-0.125, with
    // vertices at 22.5 + 45 k degrees: the hull's front edge is the segment
    // x = r cos 22.5 deg (on the 2^-10 grid), |y| <= 0.125 + r sin 22.5 deg,
    // and the CoM (y = 0) projects in front of it.
    let toe_edge = snap(
        LOWER_LEG_RADIUS_M * (std::f64::consts::PI / 8.0).cos(),
        REST_GRID_M,
    );
    assert!(com.y.abs() < 1e-12, "{com}");
    assert!(
        com.x > toe_edge + 0.1,
        "CoM {com} is well in front of {toe_edge}"
    );
    let motion = body.motion(&track);
    for protocol in protocols() {
        let result = evaluate(&motion, &protocol).expect("evaluates");
        assert_eq!(result.metrics.dyn_stability_pct, 0.0, "{}", protocol.name);
        let bos = result.metrics.bos_dist_cm.expect("outside in every frame");
        assert_close("BoS dist (cm)", bos, 100.0 * (com.x - toe_edge), 1e-9);
    }
}

/// The ZMP of METRICS.md 4 for a rigid translation (Hdot = 0).
fn rigid_zmp(com: DVec3, accel: DVec3, protocol: &Protocol) -> DVec2 {
    let d = if protocol.name == "humos" {
        M * (G - accel.z) + 1e-6
    } else {
        M * (G + accel.z)
    };
    DVec2::new(
        com.x - M * com.z * accel.x / d,
        com.y - M * com.z * accel.y / d,
    )
}

/// Evaluates the humanoid accelerating from rest at `accel` (9 frames, 20
/// fps) and checks every frame's CoM and ZMP against the closed form.
fn check_constant_acceleration(accel: [f64; 3]) -> [Vec<DVec2>; 2] {
    let body = humanoid();
    let frames = 9;
    let motion = body.motion(&accelerating(&body, frames, 20.0, accel));
    let g0 = reference_com(&body.positions, &body.faces, &body.labels);
    let a = DVec3::from_array(accel);
    protocols().map(|protocol| {
        let result = evaluate(&motion, &protocol).expect("evaluates");
        let zmp = &result.series.zmp_m;
        assert_eq!(zmp.len(), frames);
        for (t, &got) in zmp.iter().enumerate() {
            let time = t as f64 / 20.0;
            let com = g0 + a * time * time / 2.0;
            assert!(
                (result.series.com_m[t] - com).length() < 1e-12,
                "CoM frame {t}"
            );
            // Ends take their neighbour's ZMP.
            let centre = t.clamp(1, frames - 2);
            let centre_time = centre as f64 / 20.0;
            let want = rigid_zmp(g0 + a * centre_time * centre_time / 2.0, a, &protocol);
            assert!(
                (got - want).length() < 1e-10,
                "{}: frame {t}: ZMP {got} vs closed form {want} (diff {:e})",
                protocol.name,
                (got - want).length()
            );
        }
        assert_eq!(zmp[0], zmp[1]);
        assert_eq!(zmp[frames - 1], zmp[frames - 2]);
        zmp.clone()
    })
}

#[test]
fn constant_horizontal_acceleration_moves_the_zmp_back_by_gz_a_over_g() {
    // a = (800, -1600, 0) * 2^-12 m/s^2: offsets (i^2, -2 i^2, 0) * 2^-12 m.
    let a = 800.0 / 4096.0;
    let [humos, exact] = check_constant_acceleration([a, -2.0 * a, 0.0]);
    // With a_z = 0 the protocols differ only by the authors' 1e-6 in D.
    for (h, e) in humos.iter().zip(&exact) {
        assert!((*h - *e).length() < 1e-9);
    }
    // Forward acceleration puts the ZMP behind the CoM.
    assert!(humos[4].x < 0.0 && humos[4].y > 0.0);
}

#[test]
fn constant_vertical_acceleration_separates_the_protocols() {
    // a = (800, 0, 3200) * 2^-12 m/s^2: the humos protocol divides by
    // g - a_z (the authors' sign slip), exact by g + a_z.
    let a = 800.0 / 4096.0;
    let [humos, exact] = check_constant_acceleration([a, 0.0, 4.0 * a]);
    for (h, e) in humos.iter().zip(&exact) {
        assert!(h.x < e.x - 1e-3, "humos {h} is further back than exact {e}");
    }
}

/// The ZMP of every centre frame straight from METRICS.md 4, with the plain
/// per-vertex `angular_momentum_rate`; and, beside it, the ZMP that a rigid
/// body with the same CoM motion would have (Hdot = 0).
fn zmp_by_definition(motion: &Motion, protocol: &Protocol) -> Vec<(DVec2, DVec2)> {
    let segmentation = motion.segmentation().expect("segmented");
    let mass = MassModel::new(
        motion.frame(0),
        segmentation,
        protocol.cap_fan,
        protocol.mass_kg,
    )
    .expect("mass");
    let h = 1.0 / motion.fps();
    let com: Vec<DVec3> = (0..motion.frame_count())
        .map(|t| mass.centre_of_mass(motion.frame(t)))
        .collect();
    (1..motion.frame_count() - 1)
        .map(|t| {
            let accel = second_difference(com[t - 1], com[t], com[t + 1], h);
            let hdot = angular_momentum_rate(
                mass.vertex_mass_kg(),
                motion.frame(t - 1),
                motion.frame(t),
                motion.frame(t + 1),
                com[t],
                h,
            );
            let zmp = |hdot| {
                zero_moment_point(
                    com[t],
                    accel,
                    hdot,
                    protocol.mass_kg,
                    protocol.gravity_m_s2,
                    protocol.zmp_denominator,
                )
            };
            (zmp(hdot), zmp(DVec3::ZERO))
        })
        .collect()
}

fn check_against_definition(motion: &Motion) {
    for protocol in protocols() {
        let result = evaluate(motion, &protocol).expect("evaluates");
        let mut largest_hdot_effect: f64 = 0.0;
        for (i, (want, rigid)) in zmp_by_definition(motion, &protocol).iter().enumerate() {
            let t = i + 1;
            let got = result.series.zmp_m[t];
            assert!(
                (got - *want).length() < 1e-9,
                "{}: frame {t}: pipeline ZMP {got} vs definition {want} (diff {:e})",
                protocol.name,
                (got - *want).length()
            );
            largest_hdot_effect = largest_hdot_effect.max((*want - *rigid).length());
        }
        // The body is far from rigid: the angular-momentum term moves the ZMP
        // by centimetres, so a wrong Hdot could not hide below the tolerance.
        assert!(largest_hdot_effect > 0.01, "{largest_hdot_effect}");
    }
}

#[test]
fn pipeline_zmp_matches_the_definition_on_a_non_rigid_motion() {
    // Swaying, flapping, sliding, with 1 mm of per-vertex noise in every frame.
    let body = humanoid();
    let track = swaying(&body, 24, 20.0, 1e-3);
    check_against_definition(&body.motion(&track));
    // The same far from the world origin: the pipeline's sums are taken about
    // the rest frame's mean, the definition's about the CoM.
    let mut far = track.clone();
    for p in far.positions.chunks_exact_mut(3) {
        p[0] += 37.5;
        p[1] -= 12.25;
    }
    check_against_definition(&body.motion(&far));
}
