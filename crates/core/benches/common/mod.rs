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

/// Times per call of `f` and of `g` in nanoseconds, measured side by side: batches of the two
/// alternate until the budget is spent, and each time is the minimum over its batches. A ratio
/// of the two is then free of the machine's slower and faster phases.
#[allow(dead_code)]
pub fn time_pair_ns(mut f: impl FnMut(), mut g: impl FnMut()) -> (f64, f64) {
    let budget = Duration::from_millis(
        std::env::var("BENCH_MS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(150),
    );
    let once = |h: &mut dyn FnMut()| {
        let t0 = Instant::now();
        h();
        t0.elapsed().as_nanos().max(1) as f64
    };
    let (bf, bg) = (
        ((2.5e5 / once(&mut f)) as usize).clamp(1, 1_000_000),
        ((2.5e5 / once(&mut g)) as usize).clamp(1, 1_000_000),
    );
    let (mut best_f, mut best_g) = (f64::INFINITY, f64::INFINITY);
    let start = Instant::now();
    let mut runs = 0;
    while start.elapsed() < budget || runs < 5 {
        let t = Instant::now();
        for _ in 0..bf {
            f();
        }
        best_f = best_f.min(t.elapsed().as_nanos() as f64 / bf as f64);
        let t = Instant::now();
        for _ in 0..bg {
            g();
        }
        best_g = best_g.min(t.elapsed().as_nanos() as f64 / bg as f64);
        runs += 1;
    }
    (best_f, best_g)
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

/// One round of a tight multiply-add kernel on the widest vectors the CPU offers (the same
/// run-time choice as the library's kernels): twelve independent vector sums, each updated
/// `rounds` times, with a fused multiply-add instruction (`fused`) or with a multiply and an
/// add rounded separately (what the library uses, so that its results are the same bits on
/// every machine). Returns the number of multiply-adds; timed, it gives the core's peak rate.
#[allow(dead_code)]
pub fn peak_round(fused: bool, rounds: usize) -> usize {
    struct Peak {
        fused: bool,
        rounds: usize,
    }
    impl pulp::WithSimd for Peak {
        type Output = usize;
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, simd: S) -> usize {
            let x = simd.splat_f64s(std::hint::black_box(0.999_999_9));
            let y = simd.splat_f64s(std::hint::black_box(1e-7));
            let mut acc = [simd.splat_f64s(1.0); 12];
            for _ in 0..self.rounds {
                for a in &mut acc {
                    *a = if self.fused {
                        simd.mul_add_f64s(*a, x, y)
                    } else {
                        simd.add_f64s(simd.mul_f64s(*a, x), y)
                    };
                }
            }
            std::hint::black_box(&acc);
            12 * S::F64_LANES * self.rounds
        }
    }
    pulp::Arch::new().dispatch(Peak { fused, rounds })
}

/// This core's peak multiply-add rate (per ns) with `fused` multiply-adds or without,
/// measured alone.
#[allow(dead_code)]
pub fn peak_madds_per_ns(fused: bool) -> f64 {
    let madds = peak_round(fused, 2000);
    madds as f64
        / time_ns(|| {
            std::hint::black_box(peak_round(fused, 2000));
        })
}

/// The multiply-adds of the product algorithm for outer degrees `l` and inner degree `n`
/// (J ≤ 2 as (n0, n1)), `dim` coordinates — counted the way `compose/composer.rs` runs it
/// (tables, the last direction by scaling, the others by basis products or de Casteljau,
/// whichever is cheaper), ignoring skipped zeros.
#[allow(dead_code)]
pub fn madds(l: &[usize], n: [usize; 2], dim: usize) -> f64 {
    let len = |a: usize, b: usize| ((a + 1) * (b + 1)) as f64;
    let ln = |i: usize| len(i * n[0], i * n[1]);
    let mut c = 0.0;
    for &ld in l {
        // powers of U and W − U, then the basis products A_{d,i}
        c += 2.0 * (1..=ld).map(|i| ln(1) * ln(i - 1)).sum::<f64>();
        c += (0..=ld).map(|i| ln(i) * ln(ld - i)).sum::<f64>();
    }
    let k = l.len();
    let mut prefix: f64 = l[..k - 1].iter().map(|&x| (x + 1) as f64).product();
    c += prefix * (l[k - 1] + 1) as f64 * ln(l[k - 1]) * dim as f64;
    let mut cur = [l[k - 1] * n[0], l[k - 1] * n[1]];
    for d in (0..k - 1).rev() {
        let ld = l[d] + 1;
        let basis = ld as f64 * len(cur[0], cur[1]) * ln(l[d]);
        let cast: f64 = (1..ld)
            .map(|r| {
                (ld - r) as f64
                    * 2.0
                    * len(cur[0] + (r - 1) * n[0], cur[1] + (r - 1) * n[1])
                    * ln(1)
            })
            .sum();
        prefix /= ld as f64;
        c += prefix * basis.min(cast) * dim as f64;
        cur = [cur[0] + l[d] * n[0], cur[1] + l[d] * n[1]];
    }
    c
}
