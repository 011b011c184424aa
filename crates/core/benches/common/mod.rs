//! Timing helpers shared by the core benchmarks (included with `mod common;`).

use std::time::{Duration, Instant};

/// Time per call in nanoseconds: the minimum over short batches (about 0.5 ms each) until the
/// budget is spent. The machine is shared by several processes; the minimum is the batch that
/// ran undisturbed, which makes ratios measured in the same run meaningful.
pub fn time_ns(mut f: impl FnMut()) -> f64 {
    let budget = Duration::from_millis(
        std::env::var("BENCH_MS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(150),
    );
    let t0 = Instant::now();
    f();
    let one = t0.elapsed().as_nanos().max(1) as f64;
    let batch = ((5e5 / one) as usize).clamp(1, 1_000_000);
    let mut best = f64::INFINITY;
    let start = Instant::now();
    let mut runs = 0;
    while start.elapsed() < budget || runs < 5 {
        let t = Instant::now();
        for _ in 0..batch {
            f();
        }
        best = best.min(t.elapsed().as_nanos() as f64 / batch as f64);
        runs += 1;
    }
    best
}

/// A time in ns, µs or ms for the printed tables.
pub fn fmt_ns(ns: f64) -> String {
    if ns < 1e3 {
        format!("{ns:.0} ns")
    } else if ns < 1e6 {
        format!("{:.1} µs", ns / 1e3)
    } else {
        format!("{:.2} ms", ns / 1e6)
    }
}
