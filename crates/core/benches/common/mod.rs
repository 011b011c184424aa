//! Timing functions shared by the core benchmarks (included with `mod common;`).

use blossom::Point;
use blossom::bernstein::bernstein_all_into;
use blossom::tensor::TensorNet;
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

/// An allocation-free evaluator of a homogeneous tensor net (explicit Bernstein sums into
/// reused buffers): the strict sampling baseline.
#[allow(dead_code)]
#[derive(Clone)]
pub struct FastEval<T> {
    degree: Vec<usize>,
    basis: Vec<Vec<f64>>,
    scratch: Vec<T>,
}

#[allow(dead_code)]
impl<T: Point> FastEval<T> {
    pub fn new(net: &TensorNet<T>) -> Self {
        FastEval {
            degree: net.degree().to_vec(),
            basis: net.degree().iter().map(|&n| vec![0.0; n + 1]).collect(),
            scratch: vec![T::zero(); net.points().len()],
        }
    }

    pub fn eval(&mut self, pts: &[T], u: &[f64]) -> T {
        for (b, &t) in self.basis.iter_mut().zip(u) {
            bernstein_all_into(t, b);
        }
        let k = self.degree.len();
        let mut len = pts.len();
        let last = &self.basis[k - 1];
        for (r, row) in pts.chunks_exact(last.len()).enumerate() {
            self.scratch[r] = row
                .iter()
                .zip(last)
                .fold(T::zero(), |a, (&p, &w)| a + p * w);
        }
        len /= last.len();
        for d in (0..k - 1).rev() {
            let b = &self.basis[d];
            for q in 0..len / b.len() {
                let v =
                    (0..b.len()).fold(T::zero(), |a, i| a + self.scratch[q * b.len() + i] * b[i]);
                self.scratch[q] = v;
            }
            len /= b.len();
        }
        self.scratch[0]
    }
}
