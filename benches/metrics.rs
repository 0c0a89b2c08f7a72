//! The full `humos` metric set on an SMPL-sized body (6,900 vertices,
//! 13,200 faces, 20,000 pressure points) over 200 frames, reported in frames
//! per second (`Throughput::Elements(frames)`).
//!
//! `cargo bench -p humos-benches --bench metrics`

mod common;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use humos_core::{Evaluator, Protocol};

const FRAMES: usize = 200;

fn full_metric_set(c: &mut Criterion) {
    // Already at 20 fps, so the humos protocol evaluates every frame.
    let motion = common::walking_body(FRAMES, 20.0);
    let mut group = c.benchmark_group("metrics");
    group.throughput(Throughput::Elements(FRAMES as u64));
    for protocol in [Protocol::humos(), Protocol::exact()] {
        let evaluator = Evaluator::new(protocol.clone()).expect("valid protocol");
        group.bench_function(format!("{}_200_frames", protocol.name), |b| {
            b.iter(|| evaluator.evaluate(&motion).expect("evaluates"))
        });
    }
    group.finish();
}

fn single_thread(c: &mut Criterion) {
    let motion = common::walking_body(FRAMES, 20.0);
    let evaluator = Evaluator::new(Protocol::humos()).expect("valid protocol");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a thread pool");
    let mut group = c.benchmark_group("metrics_one_thread");
    group.throughput(Throughput::Elements(FRAMES as u64));
    group.bench_function("humos_200_frames", |b| {
        b.iter(|| pool.install(|| evaluator.evaluate(&motion).expect("evaluates")))
    });
    group.finish();
}

criterion_group!(benches, full_metric_set, single_thread);
criterion_main!(benches);
