//! Uneven ground (METRICS.md 8): scene meshes under a BVH, heights by
//! vertical rays, support planes.
//!
//! - The plane z = 0 given as a scene mesh reproduces the flat numbers
//!   (1e-9 m, identical counts) under both protocols, and so does the plane
//!   z = H with the body lifted by H.
//! - A box step lifts a standing body's contact onto the step: the same
//!   metrics as standing on the floor.
//! - A 10-degree slope gives the support plane's normal (1e-6).
//! - A body sunk 3 cm into a staircase step reports 3 cm penetration.
//! - Inside a closed box is below ground; off-scene points are measured to
//!   the floor plane; an empty scene is an error; the scene path does not
//!   depend on the thread count.

use glam::{DVec2, DVec3};
use humos_core::ground::{Ground, GroundError, SceneGround, SupportPlane};
use humos_core::protocol::ZmpDenominator;
use humos_core::zmp::{zero_moment_point, zero_moment_point_on_plane};
use humos_core::{Evaluator, Protocol, SequenceResult, Warning};
use humos_tests::bodies::{Body, Track, humanoid, lcg_unit, static_track, swaying};

const FPS: f64 = 20.0;

/// A horizontal square at `z` from -half to +half in x and y, cut into
/// `n x n` cells of two up-facing triangles.
fn level_grid(z: f64, half: f64, n: usize) -> Vec<[DVec3; 3]> {
    heightfield(half, n, |_, _| z)
}

/// The terrain `z = f(x, y)` over [-half, half]^2, `n x n` cells, two
/// up-facing (counter-clockwise from above) triangles per cell.
fn heightfield(half: f64, n: usize, f: impl Fn(f64, f64) -> f64) -> Vec<[DVec3; 3]> {
    let at = |i: usize, j: usize| {
        let x = -half + 2.0 * half * i as f64 / n as f64;
        let y = -half + 2.0 * half * j as f64 / n as f64;
        DVec3::new(x, y, f(x, y))
    };
    let mut tris = Vec::with_capacity(2 * n * n);
    for i in 0..n {
        for j in 0..n {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            tris.push([a, b, c]);
            tris.push([a, c, d]);
        }
    }
    tris
}

/// The closed, outward-wound box from `lo` to `hi` (12 triangles).
fn closed_box(lo: [f64; 3], hi: [f64; 3]) -> Vec<[DVec3; 3]> {
    let c = |i: usize| {
        DVec3::new(
            if i & 1 == 0 { lo[0] } else { hi[0] },
            if i & 2 == 0 { lo[1] } else { hi[1] },
            if i & 4 == 0 { lo[2] } else { hi[2] },
        )
    };
    let quads = [
        [0, 2, 3, 1], // bottom, facing down
        [4, 5, 7, 6], // top, facing up
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    quads
        .iter()
        .flat_map(|q| [[c(q[0]), c(q[1]), c(q[2])], [c(q[0]), c(q[2]), c(q[3])]])
        .collect()
}

fn scene(triangles: &[[DVec3; 3]]) -> Ground {
    Ground::scene(triangles).expect("a valid scene")
}

fn evaluate_on(body: &Body, track: &Track, protocol: Protocol, ground: Ground) -> SequenceResult {
    Evaluator::new(protocol)
        .expect("valid protocol")
        .with_ground(ground)
        .expect("valid ground")
        .evaluate(&body.motion(track))
        .expect("evaluates")
}

/// Every number of `got` equals `want` to `tol_m` metres (cm metrics to
/// 100 tol_m, L_dyn relatively), every count exactly.
#[track_caller]
fn assert_same_result(what: &str, got: &SequenceResult, want: &SequenceResult, tol_m: f64) {
    let (g, w) = (&got.metrics, &want.metrics);
    let close = |name: &str, a: f64, b: f64, tol: f64| {
        assert!((a - b).abs() <= tol, "{what}: {name} {a} vs {b}");
    };
    close(
        "penetrate_cm",
        g.penetrate_cm,
        w.penetrate_cm,
        100.0 * tol_m,
    );
    close("float_cm", g.float_cm, w.float_cm, 100.0 * tol_m);
    close(
        "dyn_stability_pct",
        g.dyn_stability_pct,
        w.dyn_stability_pct,
        0.0,
    );
    assert_eq!(g.skate_pct, w.skate_pct, "{what}: skate_pct");
    let opt = |name: &str, a: Option<f64>, b: Option<f64>, tol: f64| match (a, b) {
        (Some(a), Some(b)) => close(name, a, b, tol),
        (a, b) => assert_eq!(a, b, "{what}: {name}"),
    };
    opt(
        "skate_speed_cms",
        g.skate_speed_cms,
        w.skate_speed_cms,
        100.0 * FPS * tol_m,
    );
    opt("bos_dist_cm", g.bos_dist_cm, w.bos_dist_cm, 100.0 * tol_m);
    opt(
        "l_dyn",
        g.l_dyn,
        w.l_dyn,
        1e-6 * w.l_dyn.unwrap_or(0.0).abs() + 1e-15,
    );
    let (gs, ws) = (&got.stats, &want.stats);
    assert_eq!(gs.ground.penetrating_frames, ws.ground.penetrating_frames);
    assert_eq!(gs.ground.floating_frames, ws.ground.floating_frames);
    assert_eq!(gs.stability.stable_frames, ws.stability.stable_frames);
    assert_eq!(gs.stability.outside_frames, ws.stability.outside_frames);
    assert_eq!(
        gs.skate.map(|s| s.skating_entries),
        ws.skate.map(|s| s.skating_entries)
    );
    let (a, b) = (&got.series, &want.series);
    assert_eq!(a.contact_vertices, b.contact_vertices, "{what}: contacts");
    assert_eq!(a.cop_from_pressure, b.cop_from_pressure, "{what}: pressure");
    assert_eq!(
        a.hulls.iter().map(Option::is_some).collect::<Vec<_>>(),
        b.hulls.iter().map(Option::is_some).collect::<Vec<_>>()
    );
    for t in 0..got.frames {
        close("zmin", a.zmin_m[t], b.zmin_m[t], tol_m);
        close("zmp", a.zmp_m[t].distance(b.zmp_m[t]), 0.0, tol_m);
        close("cop", a.cop_m[t].distance(b.cop_m[t]), 0.0, tol_m);
        close(
            "hull distance",
            a.hull_distance[t].signed_m,
            b.hull_distance[t].signed_m,
            tol_m,
        );
        if let (Some(h), Some(k)) = (&a.hulls[t], &b.hulls[t]) {
            assert_eq!(h.vertices().len(), k.vertices().len(), "{what}: hull {t}");
        }
    }
}

#[test]
fn the_plane_given_as_a_scene_mesh_reproduces_the_flat_numbers() {
    let body = humanoid();
    let track = swaying(&body, 40, FPS, 0.002);
    let plane = scene(&level_grid(0.0, 4.0, 6));
    for protocol in [Protocol::humos(), Protocol::exact()] {
        let flat = evaluate_on(&body, &track, protocol.clone(), Ground::FLAT);
        assert!(flat.stats.ground.penetrating_frames > 0 && flat.stats.ground.floating_frames > 0);
        let on_mesh = evaluate_on(&body, &track, protocol.clone(), plane.clone());
        assert_same_result(protocol.name, &on_mesh, &flat, 1e-9);
        assert!(
            on_mesh
                .series
                .support_planes
                .iter()
                .all(|p| *p == SupportPlane::FLAT)
        );
        // In fact bit for bit.
        assert_eq!(on_mesh.metrics, flat.metrics);
        assert_eq!(on_mesh.series.zmp_m, flat.series.zmp_m);
        assert_eq!(on_mesh.series.hulls, flat.series.hulls);
    }
}

/// `track` with every vertex and joint moved by `offset` (in f32; exact for
/// offsets on the 2^-10 m grid and the bodies' coordinates).
fn moved(track: &Track, offset: [f32; 3]) -> Track {
    let shift = |values: &[f32]| -> Vec<f32> {
        values
            .chunks_exact(3)
            .flat_map(|p| [p[0] + offset[0], p[1] + offset[1], p[2] + offset[2]])
            .collect()
    };
    Track {
        positions: shift(&track.positions),
        joints: shift(&track.joints),
        ..track.clone()
    }
}

#[test]
fn a_raised_plane_and_a_lifted_body_give_the_flat_numbers() {
    let body = humanoid();
    let track = swaying(&body, 30, FPS, 0.0);
    let lifted = moved(&track, [0.0, 0.0, 0.25]);
    for protocol in [Protocol::humos(), Protocol::exact()] {
        let flat = evaluate_on(&body, &track, protocol.clone(), Ground::FLAT);
        let raised = evaluate_on(
            &body,
            &lifted,
            protocol.clone(),
            Ground::Plane { height_m: 0.25 },
        );
        assert_same_result("plane z = 0.25", &raised, &flat, 1e-9);
        let mesh = evaluate_on(&body, &lifted, protocol, scene(&level_grid(0.25, 3.0, 3)));
        assert_same_result("mesh z = 0.25", &mesh, &flat, 1e-9);
    }
}

#[test]
fn a_box_step_lifts_a_standing_body_onto_it() {
    let body = humanoid();
    let flat_stand = static_track(&body, 12, FPS);
    // A floor, and on it a closed 0.25 m box (bottom face on the floor).
    let mut triangles = level_grid(0.0, 3.0, 4);
    triangles.extend(closed_box([-0.5, -0.5, 0.0], [0.5, 0.5, 0.25]));
    let step = scene(&triangles);
    let on_step = moved(&flat_stand, [0.0, 0.0, 0.25]);
    for protocol in [Protocol::humos(), Protocol::exact()] {
        let flat = evaluate_on(&body, &flat_stand, protocol.clone(), Ground::FLAT);
        let got = evaluate_on(&body, &on_step, protocol.clone(), step.clone());
        assert!(got.series.contact_vertices.iter().all(|&n| n > 0));
        assert_eq!(got.metrics.penetrate_cm, 0.0);
        assert_eq!(got.metrics.float_cm, 0.0);
        assert_eq!(got.metrics.dyn_stability_pct, 100.0);
        assert!(
            got.series
                .support_planes
                .iter()
                .all(|p| *p == SupportPlane::horizontal(0.25))
        );
        assert_same_result("box step", &got, &flat, 1e-9);
        // On the floor beside the step, the same body stands on z = 0.
        let beside = moved(&flat_stand, [2.0, 0.0, 0.0]);
        let floor = evaluate_on(&body, &beside, protocol, step.clone());
        assert!(
            floor
                .series
                .support_planes
                .iter()
                .all(|p| *p == SupportPlane::FLAT)
        );
        assert_eq!(floor.series.contact_vertices, flat.series.contact_vertices);
    }
}

#[test]
fn a_slope_gives_the_support_planes_normal() {
    let body = humanoid();
    let slope = 10f64.to_radians().tan();
    let ground = scene(&heightfield(3.0, 5, |x, _| slope * x));
    // The standing body sheared onto the slope: its soles lie on it.
    let track = body.track(10, FPS, |_, _, p| [p[0], p[1], p[2] + slope * p[0]]);
    let result = evaluate_on(&body, &track, Protocol::humos(), ground);
    let want = DVec3::new(-10f64.to_radians().sin(), 0.0, 10f64.to_radians().cos());
    for plane in &result.series.support_planes {
        assert!(
            (plane.normal - want).length() < 1e-6,
            "{} vs {want}",
            plane.normal
        );
    }
    assert!(result.series.contact_vertices.iter().all(|&n| n > 0));
    assert_eq!(result.metrics.penetrate_cm, 0.0);
    assert_eq!(result.metrics.float_cm, 0.0);
    // At rest the ZMP is the CoM's vertical projection onto the slope, inside
    // the feet's hull.
    let com = result.series.com_m[5];
    assert!(result.series.zmp_m[5].distance(com.truncate()) < 1e-9);
    assert_eq!(result.metrics.dyn_stability_pct, 100.0);
}

#[test]
fn a_body_sunk_3_cm_into_a_staircase_reports_3_cm_penetration() {
    let body = humanoid();
    // Three 0.5 m deep steps along x, 0.125 m rise each, as boxes on z = 0.
    let triangles: Vec<[DVec3; 3]> = (0..3)
        .flat_map(|k| {
            let x0 = -0.25 + 0.5 * k as f64;
            closed_box([x0, -1.0, 0.0], [x0 + 0.5, 1.0, 0.125 * (k + 1) as f64])
        })
        .collect();
    let stairs = scene(&triangles);
    // Standing on the middle step (top z = 0.25), 3 cm into it.
    let track = moved(&static_track(&body, 10, FPS), [0.5, 0.0, 0.22]);
    let result = evaluate_on(&body, &track, Protocol::humos(), stairs);
    assert!(
        (result.metrics.penetrate_cm - 3.0).abs() < 1e-5,
        "{}",
        result.metrics.penetrate_cm
    );
    assert_eq!(result.stats.ground.penetrating_frames, 10);
    for z in &result.series.zmin_m {
        assert!((z + 0.03).abs() < 1e-7, "{z}");
    }
    // The sunk soles' ground points are the step's top.
    for plane in &result.series.support_planes {
        assert!(plane.is_horizontal() && (plane.offset_m - 0.25).abs() < 1e-12);
    }
}

#[test]
fn inside_a_closed_box_is_below_ground_and_off_scene_points_use_the_floor_plane() {
    let platform = SceneGround::new(&closed_box([0.0, 0.0, 0.5], [1.0, 1.0, 1.0])).expect("box");
    assert_eq!(platform.triangle_count(), 12);
    // Inside: measured up to the top.
    assert_eq!(
        platform.height_above(DVec3::new(0.5, 0.5, 0.875)),
        Some(-0.125)
    );
    // Above the top, and on it.
    assert_eq!(platform.height_above(DVec3::new(0.5, 0.5, 1.5)), Some(0.5));
    assert_eq!(platform.height_above(DVec3::new(0.5, 0.5, 1.0)), Some(0.0));
    // Beside the box, and under it (its bottom faces down): off the scene,
    // measured to the plane through its lowest vertex, z = 0.5.
    for p in [DVec3::new(3.0, 0.5, 0.75), DVec3::new(0.5, 0.5, 0.25)] {
        assert_eq!(platform.height_above(p), None);
        let h = platform.height(p);
        assert!(!h.on_scene);
        assert_eq!(h.height_m, p.z - 0.5);
    }
    // A body standing beside the scene: heights to the floor plane, and a
    // warning.
    let body = humanoid();
    let track = moved(&static_track(&body, 5, FPS), [4.0, 0.0, 0.5]);
    let result = evaluate_on(
        &body,
        &track,
        Protocol::humos(),
        Ground::Scene(platform.into()),
    );
    assert!(result.warnings.contains(&Warning::OffScene { frames: 5 }));
    assert_eq!(result.metrics.float_cm, 0.0);
    // No ground point under the contact vertices: the fallback plane z = 0.
    assert!(
        result
            .series
            .support_planes
            .iter()
            .all(|p| *p == SupportPlane::FLAT)
    );
}

#[test]
fn an_empty_scene_is_an_error_with_a_clear_message() {
    let err = Ground::scene(&[]).expect_err("no triangles");
    assert_eq!(err, GroundError::Empty);
    assert!(err.to_string().contains("no triangles"), "{err}");
    let bad = Evaluator::new(Protocol::humos())
        .expect("protocol")
        .with_ground(Ground::Plane { height_m: f64::NAN });
    assert!(bad.is_err());
}

#[test]
fn the_scene_path_does_not_depend_on_the_thread_count() {
    let body = humanoid();
    let track = moved(&swaying(&body, 40, FPS, 0.003), [0.0, 0.0, 0.05]);
    // A bumpy terrain about 5 cm high under the feet.
    let ground = scene(&heightfield(2.0, 40, |x, y| {
        0.05 + 0.01 * (3.0 * x).sin() * (2.0 * y).cos()
    }));
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a pool")
            .install(|| evaluate_on(&body, &track, Protocol::humos(), ground.clone()))
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(5));
}

#[test]
fn the_zmp_on_the_level_plane_is_the_flat_formula() {
    for key in 0..50u64 {
        let [a, b, c] = lcg_unit(key);
        let com = DVec3::new(a - 0.5, b - 0.5, 0.5 + c);
        let accel = DVec3::from_array(lcg_unit(key + 1000)) * 4.0 - 2.0;
        let hdot = DVec3::from_array(lcg_unit(key + 2000)) * 20.0 - 10.0;
        for d in [ZmpDenominator::AuthorsCode, ZmpDenominator::Textbook] {
            let flat = zero_moment_point(com, accel, hdot, 72.4, 9.8, d);
            let general =
                zero_moment_point_on_plane(com, accel, hdot, 72.4, 9.8, d, &SupportPlane::FLAT);
            assert!(general.z == 0.0 && (general.truncate() - flat).length() < 1e-12);
            let _: DVec2 = flat;
        }
    }
}

#[test]
fn skipped_height_queries_change_no_height_that_matters() {
    let body = humanoid();
    let triangles = heightfield(2.0, 40, |x, y| {
        0.05 + 0.01 * (3.0 * x).sin() * (2.0 * y).cos()
    });
    let terrain = SceneGround::new(&triangles).expect("terrain");
    // Near the terrain (far vertices skipped) and 0.6 m above it (every
    // vertex deferred, then the low ones queried after all).
    for lift in [0.05f32, 0.6] {
        let track = moved(&swaying(&body, 20, FPS, 0.003), [0.0, 0.0, lift]);
        let result = evaluate_on(
            &body,
            &track,
            Protocol::humos(),
            Ground::Scene(terrain.clone().into()),
        );
        let v = body.vertex_count();
        for t in 0..track.frames {
            let frame = &track.positions[3 * v * t..3 * v * (t + 1)];
            let all: Vec<f64> = frame
                .chunks_exact(3)
                .map(|p| {
                    terrain
                        .height(DVec3::new(p[0].into(), p[1].into(), p[2].into()))
                        .height_m
                })
                .collect();
            let lowest = all.iter().fold(f64::INFINITY, |m, h| m.min(*h));
            assert_eq!(result.series.zmin_m[t], lowest, "lift {lift}, frame {t}");
            let reachable = all.iter().filter(|h| **h < 0.05).count();
            assert!(result.series.contact_vertices[t] as usize <= reachable);
        }
        if lift < 0.1 {
            assert!(result.series.contact_vertices.iter().any(|&n| n > 0));
        } else {
            assert!(result.series.contact_vertices.iter().all(|&n| n == 0));
            assert!(result.metrics.float_cm > 40.0);
        }
    }
}
