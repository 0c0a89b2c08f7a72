//! Evaluates the benchmark body repeatedly on one thread: a fixed amount of
//! work for `perf stat` / `perf record`, whose cycle and instruction counts
//! stay meaningful on a busy machine (criterion's wall times do not).
//!
//! `cargo run --release -p humos-benches --example evaluate_loop -- REPEATS [PRESSURE_POINTS]`

#[path = "common/mod.rs"]
mod common;

use humos_core::{Evaluator, Protocol};

fn main() {
    let repeats: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(20);
    let points: usize = std::env::args()
        .nth(2)
        .and_then(|a| a.parse().ok())
        .unwrap_or(20_000);
    let motion = common::walking_body(200, 20.0);
    let protocol = Protocol {
        pressure_points: points,
        ..Protocol::humos()
    };
    let evaluator = Evaluator::new(protocol).expect("valid protocol");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a thread pool");
    let start = std::time::Instant::now();
    let mut checksum = 0.0;
    for _ in 0..repeats {
        let result = pool.install(|| evaluator.evaluate(&motion).expect("evaluates"));
        checksum += result.metrics.l_dyn.unwrap_or(0.0);
    }
    let secs = start.elapsed().as_secs_f64();
    println!(
        "{repeats} x 200 frames in {secs:.3} s: {:.0} frames/s on one thread (checksum {checksum:.6e})",
        (repeats * 200) as f64 / secs
    );
}
