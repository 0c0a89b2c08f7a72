//! Height queries against a scene mesh (METRICS.md 8): vertical rays through
//! the obvhs BVH of a ~100,000-triangle terrain, in points per second
//! (`Throughput::Elements(points)`), on one thread and across the pool; and
//! the BVH build; and the full metric set of the `metrics` bench on that
//! terrain (frames per second on the scene path).
//!
//! `cargo bench -p humos-benches --bench ground`

mod common;

use std::sync::Arc;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::DVec3;
use humos_core::ground::{Ground, GroundHeight, SceneGround};
use humos_core::{Evaluator, Protocol};
use rayon::prelude::*;

/// Cells per side: 2 x 224^2 = 100,352 triangles.
const CELLS: usize = 224;
/// Half the terrain's side (m): a 20 m square, 9 cm cells.
const HALF_M: f64 = 10.0;
/// Query points: about one SMPL body's vertices, a frame's worth.
const POINTS: usize = 6_890;

/// A rolling terrain (a few decimetres of relief), two up-facing triangles
/// per cell.
fn terrain() -> Vec<[DVec3; 3]> {
    let at = |i: usize, j: usize| {
        let x = -HALF_M + 2.0 * HALF_M * i as f64 / CELLS as f64;
        let y = -HALF_M + 2.0 * HALF_M * j as f64 / CELLS as f64;
        DVec3::new(
            x,
            y,
            0.2 * (0.7 * x).sin() * (0.5 * y).cos() + 0.05 * (3.0 * x + y).sin(),
        )
    };
    let mut tris = Vec::with_capacity(2 * CELLS * CELLS);
    for i in 0..CELLS {
        for j in 0..CELLS {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            tris.push([a, b, c]);
            tris.push([a, c, d]);
        }
    }
    tris
}

/// `POINTS` points in a body-sized box (0.6 x 0.6 x 1.8 m) over the
/// terrain, flat `(N, 3)` f32 as a frame holds them (a fixed LCG).
fn body_points() -> Vec<f32> {
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..POINTS)
        .flat_map(|_| {
            [
                (1.3 + 0.6 * next()) as f32,
                (-0.4 + 0.6 * next()) as f32,
                (-0.1 + 1.8 * next()) as f32,
            ]
        })
        .collect()
}

fn height_queries(c: &mut Criterion) {
    let scene = SceneGround::new(&terrain()).expect("a terrain");
    assert!(scene.triangle_count() > 100_000);
    let points = body_points();
    let mut group = c.benchmark_group("ground_heights");
    group.throughput(Throughput::Elements(POINTS as u64));
    let mut out: Vec<GroundHeight> = Vec::with_capacity(POINTS);
    group.bench_function("terrain_100k_one_thread", |b| {
        b.iter(|| {
            out.clear();
            scene.heights(&points, &mut out);
            out.len()
        })
    });
    // As the evaluator uses it: frames (here, chunks) in parallel.
    group.bench_function("terrain_100k_all_threads", |b| {
        b.iter(|| {
            points
                .par_chunks(3 * 256)
                .map(|chunk| {
                    let mut local = Vec::with_capacity(256);
                    scene.heights(chunk, &mut local);
                    local.len()
                })
                .sum::<usize>()
        })
    });
    group.finish();
}

fn bvh_build(c: &mut Criterion) {
    let triangles = terrain();
    let mut group = c.benchmark_group("ground_bvh_build");
    group.sample_size(10);
    group.throughput(Throughput::Elements(triangles.len() as u64));
    group.bench_function("terrain_100k", |b| {
        b.iter(|| SceneGround::new(&triangles).expect("a terrain"))
    });
    group.finish();
}

fn metrics_on_scene(c: &mut Criterion) {
    const FRAMES: usize = 200;
    let motion = common::walking_body(FRAMES, 20.0);
    let scene = Ground::Scene(Arc::new(SceneGround::new(&terrain()).expect("a terrain")));
    let evaluator = Evaluator::new(Protocol::humos())
        .expect("valid protocol")
        .with_ground(scene)
        .expect("valid ground");
    let mut group = c.benchmark_group("metrics_on_scene");
    group.throughput(Throughput::Elements(FRAMES as u64));
    group.bench_function("humos_200_frames_terrain_100k", |b| {
        b.iter(|| evaluator.evaluate(&motion).expect("evaluates"))
    });
    group.finish();
}

criterion_group!(benches, height_queries, bvh_build, metrics_on_scene);
criterion_main!(benches);
