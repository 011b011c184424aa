//! The arithmetic of the composer: sums of products of two-parameter polynomials in the scaled
//! Bernstein basis, where a product is a plain convolution of the coefficient arrays
//! (docs/MATH.md §2.2: in the scaled basis p(t) = Σ a_i t^i (1−t)^{m−i}, the product with
//! q(t) = Σ b_j t^j (1−t)^{n−j} has the coefficients Σ_{i+j=k} a_i b_j), and the first step
//! of the contraction, where each coefficient of a basis polynomial is multiplied by an outer
//! control point.
//!
//! Both run *register-blocked*: each output number is summed in a register over all its terms
//! and stored once, instead of being read and written once per term. A convolution computes
//! two output rows at a time, in blocks of up to four vectors per row (eight independent vector
//! sums, whose additions overlap in the pipeline); each shifted row of the point polynomial,
//! loaded once, serves both output rows. The loops are compiled once per instruction set and chosen at run
//! time with [`pulp::Arch`] (AVX-512 or AVX2 on x86-64, NEON on aarch64, the baseline
//! otherwise), so one binary uses the widest vectors of the machine it runs on.
//!
//! The terms of every output number are added in exactly the order of the unblocked loops
//! (term after term, and within a term the scalar polynomial's coefficients in row-major order),
//! with a multiply and an add rounded separately: no fused multiply-add. The results are
//! therefore the same bits on every machine and equal those of the general path, which the
//! tests check with `==`.

use super::{Deg, len};

/// The multiply-adds below which [`conv_sum`] runs the textbook loops.
const SMALL: usize = 256;

/// Reusable scratch space of [`conv_sum`].
#[derive(Debug, Clone, Default)]
pub(super) struct Scratch {
    /// The rows of every `b_p` with zeros on both sides.
    pad: Vec<f64>,
    /// The terms of two output rows: (where the shifted row of `b` starts in `pad`, the
    /// coefficients of `a` it is multiplied by in the first and in the second row).
    list: Vec<(usize, [f64; 2])>,
}

/// `out = Σ_p a_p ∗ b_p` for `terms` pairs: `a_p` scalar coefficients of degree `da` at
/// `a[p·a_stride..]`, `b_p` point coefficients of degree `db` (`dim` interleaved numbers per
/// coefficient, row-major) at `b[p·b_stride..]`. `out` (degree `da + db`, at least its size) is
/// overwritten. `arch` is the instruction set to run on.
#[allow(clippy::too_many_arguments)]
pub(super) fn conv_sum(
    arch: pulp::Arch,
    a: &[f64],
    a_stride: usize,
    b: &[f64],
    b_stride: usize,
    terms: usize,
    da: Deg,
    db: Deg,
    dim: usize,
    out: &mut [f64],
    scratch: &mut Scratch,
) {
    let (a0, a1) = (da[0] + 1, da[1] + 1);
    let (b0, b1) = (db[0] + 1, db[1] + 1);
    let out_len = len([da[0] + db[0], da[1] + db[1]]) * dim;
    let out = &mut out[..out_len];
    if terms == 0 {
        out.fill(0.0);
        return;
    }
    if terms == 1 && b0 * b1 == 1 {
        // One constant point: out_f = a_f·b.
        for (o, &x) in out.chunks_exact_mut(dim).zip(&a[..a0 * a1]) {
            for (oc, &y) in o.iter_mut().zip(&b[..dim]) {
                *oc = y * x;
            }
        }
        return;
    }
    if terms * a0 * a1 * b0 * b1 * dim <= SMALL {
        // Too small for the set-up of the blocked loops to pay: the textbook loops (the same
        // additions in the same order).
        out.fill(0.0);
        let ro = (a1 + b1 - 1) * dim;
        let rb = b1 * dim;
        for p in 0..terms {
            let (ap, bp) = (&a[p * a_stride..][..a0 * a1], &b[p * b_stride..]);
            for (ia, &x) in ap.iter().enumerate() {
                if x == 0.0 {
                    continue;
                }
                let (i0, i1) = (ia / a1, ia % a1);
                for (j0, src) in bp[..b0 * rb].chunks_exact(rb).enumerate() {
                    let base = (i0 + j0) * ro + i1 * dim;
                    for (o, &y) in out[base..base + rb].iter_mut().zip(src) {
                        *o += y * x;
                    }
                }
            }
        }
        return;
    }
    let rb = b1 * dim;
    let lead = (a1 - 1) * dim;
    let pw = rb + 2 * lead;
    let pad = &mut scratch.pad;
    pad.resize(terms * b0 * pw, 0.0);
    for p in 0..terms {
        for j0 in 0..b0 {
            let src = &b[p * b_stride + j0 * rb..][..rb];
            let row = &mut pad[(p * b0 + j0) * pw..][..pw];
            row[..lead].fill(0.0);
            row[lead..lead + rb].copy_from_slice(src);
            row[lead + rb..].fill(0.0);
        }
    }
    arch.dispatch(Rows {
        a,
        a_stride,
        terms,
        a0,
        a1,
        b0,
        pw,
        dim,
        pad: &scratch.pad,
        list: &mut scratch.list,
        out,
    });
}

/// The rows of a [`conv_sum`] (shapes as there; `pw` numbers per padded row of `b`), as one
/// operation compiled for each instruction set.
struct Rows<'a> {
    a: &'a [f64],
    a_stride: usize,
    terms: usize,
    a0: usize,
    a1: usize,
    b0: usize,
    pw: usize,
    dim: usize,
    pad: &'a [f64],
    list: &'a mut Vec<(usize, [f64; 2])>,
    out: &'a mut [f64],
}

impl pulp::WithSimd for Rows<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) {
        let (a0, a1, b0, pw, dim) = (self.a0, self.a1, self.b0, self.pw, self.dim);
        let rows = a0 + b0 - 1;
        let ro = self.out.len() / rows;
        let list = self.list;
        // Two output rows at a time: each shifted row of b, loaded once, serves both.
        for (pair, out) in self.out.chunks_mut(2 * ro).enumerate() {
            let r0 = 2 * pair;
            // The terms of rows r0 and r0 + 1, in the order of their sums: p, then b's row
            // j0 from the last to the first (i0 = r − j0 rising), then the shift i1. A row's
            // coefficient is 0 where its i0 is out of range; terms zero in both rows are left
            // out (they add nothing).
            list.clear();
            let last = (r0 + 1).min(rows - 1);
            for p in 0..self.terms {
                let a = &self.a[p * self.a_stride..][..a0 * a1];
                // Row i0 = r − j0 of a_p, where it exists.
                let arow = |r: usize, j0: usize| {
                    (r <= last && r >= j0 && r - j0 < a0).then(|| &a[(r - j0) * a1..][..a1])
                };
                for j0 in (r0.saturating_sub(a0 - 1)..=last.min(b0 - 1)).rev() {
                    let base = (p * b0 + j0) * pw + (a1 - 1) * dim;
                    let (x, y) = (arow(r0, j0), arow(r0 + 1, j0));
                    for i1 in 0..a1 {
                        let c = [x.map_or(0.0, |x| x[i1]), y.map_or(0.0, |y| y[i1])];
                        if c != [0.0, 0.0] {
                            list.push((base - i1 * dim, c));
                        }
                    }
                }
            }
            let two = out.len() == 2 * ro;
            Row {
                pad: self.pad,
                list,
                out,
                two,
            }
            .run(simd);
        }
    }
}

/// One or two output rows of a [`conv_sum`].
struct Row<'a> {
    pad: &'a [f64],
    list: &'a [(usize, [f64; 2])],
    /// One or two rows.
    out: &'a mut [f64],
    /// Whether `out` holds two rows.
    two: bool,
}

impl Row<'_> {
    /// The rows in blocks of four, two and one vectors (eight vector sums in registers for
    /// two rows, so that the additions of independent sums overlap); a last partial vector
    /// is computed again as the vector that ends at the row's end (the same sums, written
    /// twice), and a row shorter than a vector number by number.
    #[inline(always)]
    fn run<S: pulp::Simd>(mut self, simd: S) {
        if self.two {
            self.blocks::<S, 2>(simd);
        } else {
            self.blocks::<S, 1>(simd);
        }
    }

    /// The `R` rows of `out` in blocks.
    #[inline(always)]
    fn blocks<S: pulp::Simd, const R: usize>(&mut self, simd: S) {
        let (ro, l) = (self.out.len() / R, S::F64_LANES);
        let mut t = 0;
        while t + 4 * l <= ro {
            self.put::<S, 4, R>(simd, t);
            t += 4 * l;
        }
        if t + 2 * l <= ro {
            self.put::<S, 2, R>(simd, t);
            t += 2 * l;
        }
        if t + l <= ro {
            self.put::<S, 1, R>(simd, t);
            t += l;
        }
        if t < ro {
            if ro >= l {
                self.put::<S, 1, R>(simd, ro - l);
            } else {
                for t in t..ro {
                    self.put::<pulp::Scalar, 1, R>(pulp::Scalar::new(), t);
                }
            }
        }
    }

    /// Computes and stores `V` vectors from position `t` of each of the `R` rows: Σ over the
    /// listed terms of the row's coefficient times the shifted row of `b`, in the list's
    /// order.
    #[inline(always)]
    fn put<S: pulp::Simd, const V: usize, const R: usize>(&mut self, simd: S, t: usize) {
        let mut acc = [[simd.splat_f64s(0.0); V]; R];
        for &(off, x) in self.list {
            let s = load::<S, V>(self.pad, off + t);
            for k in 0..R {
                let x = simd.splat_f64s(x[k]);
                for v in 0..V {
                    acc[k][v] = simd.add_f64s(acc[k][v], simd.mul_f64s(s[v], x));
                }
            }
        }
        let ro = self.out.len() / R;
        for (k, acc) in acc.iter().enumerate() {
            S::as_mut_simd_f64s(&mut self.out[k * ro + t..][..V * S::F64_LANES])
                .0
                .copy_from_slice(acc);
        }
    }
}

/// `V` vectors of `row` from position `t` (unaligned).
#[inline(always)]
fn load<S: pulp::Simd, const V: usize>(row: &[f64], t: usize) -> [S::f64s; V] {
    let v = S::as_simd_f64s(&row[t..][..V * S::F64_LANES]).0;
    std::array::from_fn(|i| v[i])
}

/// The first step of the contraction: `out[f·dim + c] = Σ_i a_i[f]·x_i[c]` for `terms` basis
/// polynomials `a_i` of `sz` coefficients at `a[i·sz..]` and points `x_i` (`dim` numbers at
/// `x[i·dim..]`); `out` (`sz·dim` numbers) is overwritten. The terms are added in the order
/// of `i`, on the instruction set `arch`.
pub(super) fn scale_sum(
    arch: pulp::Arch,
    a: &[f64],
    x: &[f64],
    terms: usize,
    sz: usize,
    dim: usize,
    out: &mut [f64],
) {
    let out = &mut out[..sz * dim];
    arch.dispatch(|| match dim {
        1 => scale_points::<1>(a, x, terms, sz, out),
        2 => scale_points::<2>(a, x, terms, sz, out),
        3 => scale_points::<3>(a, x, terms, sz, out),
        4 => scale_points::<4>(a, x, terms, sz, out),
        _ => {
            out.fill(0.0);
            for i in 0..terms {
                let xi = &x[i * dim..(i + 1) * dim];
                for (o, &ai) in out.chunks_exact_mut(dim).zip(&a[i * sz..(i + 1) * sz]) {
                    for (oc, &xc) in o.iter_mut().zip(xi) {
                        *oc += xc * ai;
                    }
                }
            }
        }
    });
}

/// [`scale_sum`] for points of `D` numbers, 8 coefficients at a time (one sum per
/// coordinate and coefficient in registers).
#[inline(always)]
fn scale_points<const D: usize>(a: &[f64], x: &[f64], terms: usize, sz: usize, out: &mut [f64]) {
    let mut f0 = 0;
    while f0 + SCALE_BLOCK <= sz {
        scale_block::<D>(a, x, terms, sz, f0, SCALE_BLOCK, out);
        f0 += SCALE_BLOCK;
    }
    if f0 < sz {
        scale_block::<D>(a, x, terms, sz, f0, sz - f0, out);
    }
}

/// Coefficients per block of [`scale_points`].
const SCALE_BLOCK: usize = 8;

/// Coefficients `f0 .. f0 + n` (n ≤ [`SCALE_BLOCK`]) of [`scale_points`].
#[inline(always)]
fn scale_block<const D: usize>(
    a: &[f64],
    x: &[f64],
    terms: usize,
    sz: usize,
    f0: usize,
    n: usize,
    out: &mut [f64],
) {
    let mut acc = [[0.0; SCALE_BLOCK]; D];
    for i in 0..terms {
        let ai = &a[i * sz + f0..][..n];
        let xi = &x[i * D..(i + 1) * D];
        for (accc, &xc) in acc.iter_mut().zip(xi) {
            for (o, &y) in accc.iter_mut().zip(ai) {
                *o += xc * y;
            }
        }
    }
    for (k, o) in out[f0 * D..(f0 + n) * D].chunks_exact_mut(D).enumerate() {
        for (c, oc) in o.iter_mut().enumerate() {
            *oc = acc[c][k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every instruction set this CPU runs: the baseline, and AVX2 and AVX-512 where present.
    /// Prints which ones a test compares; with `CI` set, a CPU that has AVX2 or AVX-512 whose
    /// path the tests cannot run fails ([`uncovered`]): CI must check what users' CPUs run.
    fn arches() -> Vec<pulp::Arch> {
        #[allow(unused_mut)]
        let mut v = vec![pulp::Arch::Scalar];
        #[cfg(target_arch = "x86_64")]
        {
            if let Some(s) = pulp::x86::V3::try_new() {
                v.push(pulp::Arch::V3(s));
            }
            if let Some(s) = pulp::x86::V4::try_new() {
                v.push(pulp::Arch::V4(s));
            }
        }
        #[cfg(target_arch = "aarch64")]
        v.push(pulp::Arch::new());
        let names: Vec<&str> = v.iter().map(arch_name).collect();
        let detected = cpu_sets();
        println!(
            "instruction sets compared: {}; the CPU has: {}",
            names.join(", "),
            if detected.is_empty() {
                "none of AVX2, AVX-512".to_string()
            } else {
                detected.join(", ")
            }
        );
        let missing = uncovered(&detected, &names);
        if in_ci() && !missing.is_empty() {
            panic!(
                "the CPU has {} but the kernel tests did not run it (CI must compare every \
                 instruction set the CPU has)",
                missing.join(", ")
            );
        }
        v
    }

    /// The name of an instruction set of [`pulp::Arch`].
    fn arch_name(a: &pulp::Arch) -> &'static str {
        match a {
            pulp::Arch::Scalar => "scalar",
            #[cfg(target_arch = "x86_64")]
            pulp::Arch::V3(_) => "AVX2",
            #[cfg(target_arch = "x86_64")]
            pulp::Arch::V4(_) => "AVX-512",
            _ => "native",
        }
    }

    /// AVX2 and AVX-512 as the CPU reports them (not as pulp does).
    fn cpu_sets() -> Vec<&'static str> {
        #[allow(unused_mut)]
        let mut v = Vec::new();
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                v.push("AVX2");
            }
            if std::arch::is_x86_feature_detected!("avx512f") {
                v.push("AVX-512");
            }
        }
        v
    }

    /// The instruction sets of `detected` that `covered` lacks.
    fn uncovered<'a>(detected: &[&'a str], covered: &[&str]) -> Vec<&'a str> {
        detected
            .iter()
            .filter(|d| !covered.contains(d))
            .copied()
            .collect()
    }

    /// Whether `CI` is set (and not empty, `0` or `false`).
    fn in_ci() -> bool {
        std::env::var("CI").is_ok_and(|v| {
            let v = v.trim();
            !(v.is_empty() || v == "0" || v.eq_ignore_ascii_case("false"))
        })
    }

    /// The coverage rule: a set the CPU has and the tests skipped is named; none is named
    /// when every one was run, or when the CPU has none.
    #[test]
    fn an_instruction_set_the_cpu_has_and_the_tests_skip_is_named() {
        assert_eq!(
            uncovered(&["AVX2", "AVX-512"], &["scalar", "AVX2"]),
            vec!["AVX-512"]
        );
        assert_eq!(uncovered(&["AVX2"], &["scalar"]), vec!["AVX2"]);
        assert!(uncovered(&["AVX2"], &["scalar", "AVX2"]).is_empty());
        assert!(uncovered(&[], &["scalar"]).is_empty());
        // The baseline is always compared.
        assert_eq!(arches().first().map(arch_name), Some("scalar"));
    }

    /// A deterministic sequence of numbers in (−1, 1), with some exact zeros.
    fn numbers(n: usize, seed: u64) -> Vec<f64> {
        let mut x = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
        (0..n)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                if x.is_multiple_of(7) {
                    0.0
                } else {
                    (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
                }
            })
            .collect()
    }

    /// The textbook sum of convolutions, term after term, each in a's row-major order.
    fn reference(a: &[f64], b: &[f64], terms: usize, da: Deg, db: Deg, dim: usize) -> Vec<f64> {
        let (a0, a1, b0, b1) = (da[0] + 1, da[1] + 1, db[0] + 1, db[1] + 1);
        let ro = a1 + b1 - 1;
        let mut out = vec![0.0; (a0 + b0 - 1) * ro * dim];
        for p in 0..terms {
            let (ap, bp) = (&a[p * a0 * a1..], &b[p * b0 * b1 * dim..]);
            for i0 in 0..a0 {
                for i1 in 0..a1 {
                    let x = ap[i0 * a1 + i1];
                    if x == 0.0 {
                        continue;
                    }
                    for j0 in 0..b0 {
                        for j1 in 0..b1 {
                            for c in 0..dim {
                                let o = ((i0 + j0) * ro + i1 + j1) * dim + c;
                                out[o] += bp[(j0 * b1 + j1) * dim + c] * x;
                            }
                        }
                    }
                }
            }
        }
        out
    }

    /// On every instruction set, and for shapes that reach every block width, the two-row
    /// and one-row paths and the number-by-number tail, the sums are bit for bit those of
    /// the textbook loops (the same additions in the same order).
    #[test]
    fn convolution_sums_equal_the_textbook_loops_on_every_instruction_set() {
        let mut scratch = Scratch::default();
        let mut seed = 1;
        for arch in arches() {
            for da in [[0, 0], [0, 3], [3, 3], [2, 5], [9, 9], [1, 0]] {
                for db in [[0, 0], [0, 1], [4, 0], [9, 9], [12, 15], [3, 26]] {
                    for (terms, dim) in [(1, 1), (2, 3), (4, 4), (3, 2), (1, 7)] {
                        seed += 1;
                        let (la, lb) = (len(da), len(db) * dim);
                        let a = numbers(terms * la, seed);
                        let b = numbers(terms * lb, seed + 1000);
                        let want = reference(&a, &b, terms, da, db, dim);
                        let mut got = vec![f64::NAN; want.len() + 3];
                        conv_sum(
                            arch,
                            &a,
                            la,
                            &b,
                            lb,
                            terms,
                            da,
                            db,
                            dim,
                            &mut got,
                            &mut scratch,
                        );
                        assert_eq!(got[..want.len()], want[..], "{da:?} {db:?} {terms} {dim}");
                        assert!(got[want.len()..].iter().all(|x| x.is_nan()));
                    }
                }
            }
        }
    }

    /// The first contraction step equals Σ_i a_i[f]·x_i[c] summed in the order of i, bit for
    /// bit, on every instruction set and for every point dimension.
    #[test]
    fn scaled_sums_equal_the_textbook_loops_on_every_instruction_set() {
        for arch in arches() {
            for dim in 1..=6 {
                for (terms, sz) in [(1, 1), (4, 100), (3, 13), (7, 8), (2, 17)] {
                    let a = numbers(terms * sz, (dim * 31 + sz) as u64);
                    let x = numbers(terms * dim, (dim * 7 + terms) as u64);
                    let mut want = vec![0.0; sz * dim];
                    for i in 0..terms {
                        for f in 0..sz {
                            for c in 0..dim {
                                want[f * dim + c] += x[i * dim + c] * a[i * sz + f];
                            }
                        }
                    }
                    let mut got = vec![f64::NAN; sz * dim];
                    scale_sum(arch, &a, &x, terms, sz, dim, &mut got);
                    assert_eq!(got, want, "dim {dim}, {terms} terms of {sz}");
                }
            }
        }
    }
}
