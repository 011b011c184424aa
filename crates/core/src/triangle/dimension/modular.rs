//! The rank of sparse integer systems modulo word-size primes, and what it proves.
//!
//! # Reduction
//! A rational condition row is first scaled by the lcm of its denominators and divided by the
//! content ([`IntRow::from_rational`]), which keeps its span; the integer matrix A has the
//! rank of the rational one. Every entry is then reduced modulo a prime p: the integer rows
//! have no denominators, so *every* p is usable (this is numerator · denominator⁻¹ mod p,
//! times the row's lcm, for each p that divides no denominator).
//!
//! # Which way the bounds go
//! * **rank_p(A) ≤ rank_ℚ(A) for every p.** A minor that is non-zero mod p is a non-zero
//!   integer. So the dimension `N − rank_p` is an **upper** bound of the true dimension,
//!   proven by a single prime.
//! * **Equality fails only for finitely many p.** Let R = rank_ℚ(A) and M a non-zero R × R
//!   minor. If rank_p(A) < R, every R × R minor vanishes mod p, so p | M. By Hadamard's
//!   inequality `|M| ≤ Π ‖rows of M‖₂ ≤ Π_i ‖a_i‖₂ ≤ 2^L` with `L = Σ_i log₂ ‖a_i‖₂` over the
//!   non-zero rows of A (each has norm ≥ 1), see [`log2_hadamard`]. A prime p ≥ 2⁶¹ that
//!   divides M is one of at most `B = ⌊L / 61⌋` such primes. If 2^L is below one of the
//!   primes used, that prime cannot divide M and its rank is exact (a proof).
//! * **Random primes.** The primes are drawn uniformly among the primes in [2⁶¹, 2⁶²)
//!   ([`random_prime`]: uniform candidates in the interval, deterministic Miller–Rabin,
//!   rejection).
//!   By Rosser–Schoenfeld, `π(x) > x / ln x` (x ≥ 17) and `π(x) < 1.25506 x / ln x` (x > 1),
//!   so that interval holds more than `2⁶¹ (2/62 − 1.25506/61) / ln 2 > 2⁵⁵` primes. One
//!   random prime is bad with probability at most `q = B / 2⁵⁵`; the largest rank over k
//!   independent primes is wrong only when all k are bad: probability `≤ q^k`, i.e.
//!   `log₂ P(wrong) ≤ k (log₂ B − 55)` ([`failure_log2`]).
//! * A matching lower bound of the dimension (a theorem, e.g. Schumaker's, or the number of
//!   unknowns minus the number of rows) turns the modular upper bound into a proof.
//!
//! # Arithmetic
//! Primes below 2⁶² with Montgomery multiplication ([`Field`], R = 2⁶⁴, one 64 × 64 → 128
//! bit product and one reduction): the probability bound per prime is then about 2⁻⁵⁵ · B, so
//! two primes give far below 2⁻⁶⁴ for any mesh this crate accepts, where 31-bit primes would
//! need five or more. The products fit u128 since p² + 2⁶⁴p < 2¹²⁷.
//!
//! # Elimination
//! [`eliminate`] is right-looking sparse Gaussian elimination with a fixed column order and a
//! dynamic row choice: columns are taken in the given order; of the rows whose leading
//! (first non-zero, in that order) column is the current one, the shortest becomes the pivot
//! and is subtracted from the others, which then move to the bucket of their new leading
//! column; a column with no row is free. The pivot columns are therefore those of the row
//! echelon form for that column order: column j is a pivot iff it is independent of the
//! columns before it (mod p). Fill is limited by the order: [`dissection_order`] is a
//! geometric nested dissection of the unknowns (split at the median of the longer side of
//! the bounding box, the unknowns of one half that share a row with the other half form the
//! separator and come after both halves), as for sparse Cholesky on planar meshes.

use crate::triangle::exact::IntRow;
use num_bigint::Sign;
use num_traits::ToPrimitive;
use rayon::prelude::*;

/// Arithmetic modulo an odd prime p < 2⁶² in Montgomery form (x stored as x·2⁶⁴ mod p).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Field {
    p: u64,
    /// −p⁻¹ mod 2⁶⁴.
    neg_inv: u64,
    /// 2¹²⁸ mod p.
    r2: u64,
}

impl Field {
    /// The field of an odd modulus 2 < p < 2⁶² (`None` otherwise; primality is the caller's:
    /// see [`is_prime`]).
    pub fn new(p: u64) -> Option<Field> {
        if p < 3 || p.is_multiple_of(2) || p >= 1 << 62 {
            return None;
        }
        // Newton iteration for p⁻¹ mod 2⁶⁴: x = p is right to 3 bits, each step doubles.
        let mut x = p;
        for _ in 0..5 {
            x = x.wrapping_mul(2u64.wrapping_sub(p.wrapping_mul(x)));
        }
        let r = ((1u128 << 64) % p as u128) as u64;
        let r2 = ((r as u128 * r as u128) % p as u128) as u64;
        Some(Field {
            p,
            neg_inv: x.wrapping_neg(),
            r2,
        })
    }

    /// The modulus.
    pub fn modulus(&self) -> u64 {
        self.p
    }

    /// ⌊log₂ p⌋ (2^⌊log₂ p⌋ ≤ p).
    pub fn floor_log2(&self) -> u32 {
        63 - self.p.leading_zeros()
    }

    #[inline]
    fn redc(&self, t: u128) -> u64 {
        let m = (t as u64).wrapping_mul(self.neg_inv);
        let u = ((t + m as u128 * self.p as u128) >> 64) as u64;
        if u >= self.p { u - self.p } else { u }
    }

    /// a·b (Montgomery forms).
    #[inline]
    pub fn mul(&self, a: u64, b: u64) -> u64 {
        self.redc(a as u128 * b as u128)
    }

    /// a + b (Montgomery forms).
    #[inline]
    pub fn add(&self, a: u64, b: u64) -> u64 {
        self.sub(a, self.sub(0, b))
    }

    /// a − b (Montgomery forms).
    #[inline]
    pub fn sub(&self, a: u64, b: u64) -> u64 {
        if a >= b { a - b } else { a + self.p - b }
    }

    /// The Montgomery form of the residue of a.
    pub fn from_u64(&self, a: u64) -> u64 {
        self.mul(a % self.p, self.r2)
    }

    /// The residue (in 0..p) of a Montgomery form.
    pub fn to_u64(&self, a: u64) -> u64 {
        self.redc(a as u128)
    }

    /// The Montgomery form of an integer's residue.
    pub fn from_bigint(&self, v: &num_bigint::BigInt) -> u64 {
        let m = (v.magnitude() % self.p).to_u64().unwrap_or(0);
        let m = if v.sign() == Sign::Minus && m != 0 {
            self.p - m
        } else {
            m
        };
        self.from_u64(m)
    }

    /// The inverse of a non-zero Montgomery form (`None` for 0).
    pub fn inv(&self, a: u64) -> Option<u64> {
        let x = self.to_u64(a);
        if x == 0 {
            return None;
        }
        // Extended Euclid on (x, p).
        let (mut r0, mut r1) = (self.p as i128, x as i128);
        let (mut t0, mut t1) = (0i128, 1i128);
        while r1 != 0 {
            let q = r0 / r1;
            (r0, r1) = (r1, r0 - q * r1);
            (t0, t1) = (t1, t0 - q * t1);
        }
        let y = t0.rem_euclid(self.p as i128) as u64;
        Some(self.from_u64(y))
    }
}

fn mulmod(a: u64, b: u64, m: u64) -> u64 {
    ((a as u128 * b as u128) % m as u128) as u64
}

fn powmod(mut a: u64, mut e: u64, m: u64) -> u64 {
    let mut r = 1 % m;
    a %= m;
    while e > 0 {
        if e & 1 == 1 {
            r = mulmod(r, a, m);
        }
        a = mulmod(a, a, m);
        e >>= 1;
    }
    r
}

/// Deterministic primality for u64: Miller–Rabin with the first twelve primes as bases,
/// which is exact below 3.3 · 10²⁴ (Sorenson–Webster 2015).
pub fn is_prime(n: u64) -> bool {
    const BASES: [u64; 12] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];
    if n < 2 {
        return false;
    }
    for &b in &BASES {
        if n.is_multiple_of(b) {
            return n == b;
        }
    }
    let s = (n - 1).trailing_zeros();
    let d = (n - 1) >> s;
    'base: for &a in &BASES {
        let mut x = powmod(a, d, n);
        if x == 1 || x == n - 1 {
            continue;
        }
        for _ in 1..s {
            x = mulmod(x, x, n);
            if x == n - 1 {
                continue 'base;
            }
        }
        return false;
    }
    true
}

/// 64 random bits from the operating system's randomness (the keys of std's `RandomState`).
fn random_u64(counter: u64) -> u64 {
    use std::hash::{BuildHasher, Hasher};
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u64(counter);
    h.finish()
}

/// The lower end of the prime range: the primes are drawn from [2⁶¹, 2⁶²).
pub const PRIME_BITS: u32 = 61;

/// log₂ of a proven lower bound of the number of primes in [2⁶¹, 2⁶²) (see the module
/// documentation).
pub const LOG2_PRIME_COUNT: f64 = 55.0;

/// A prime drawn uniformly among the primes in [2⁶¹, 2⁶²) (rejection sampling of uniform
/// candidates).
pub fn random_prime() -> u64 {
    let mut c = 0u64;
    loop {
        c += 1;
        let x = (random_u64(c) >> 3) | (1 << PRIME_BITS);
        if is_prime(x) {
            return x;
        }
    }
}

/// An upper bound of log₂ ‖row‖₂ (0 for a zero row): with |v| < 2^{b(v)},
/// `‖row‖² < Σ 2^{2b}`.
fn log2_norm(row: &IntRow) -> f64 {
    let bits: Vec<u64> = row.vals.iter().map(|v| v.bits()).collect();
    let Some(&mb) = bits.iter().max() else {
        return 0.0;
    };
    let s: f64 = bits
        .iter()
        .map(|&b| (2.0 * (b as f64 - mb as f64)).exp2())
        .sum();
    // A little slack for the rounding of the f64 sum and logarithm.
    mb as f64 + 0.5 * s.log2() + 1e-9
}

/// L = Σ_i log₂ ‖a_i‖₂ over the rows: every non-zero minor of the matrix has absolute value at
/// most 2^L (Hadamard).
pub fn log2_hadamard(rows: &[IntRow]) -> f64 {
    rows.iter().map(log2_norm).sum()
}

/// The number of primes ≥ 2⁶¹ that can divide a non-zero integer of absolute value < 2^L:
/// ⌊L / 61⌋.
pub fn bad_prime_bound(log2_h: f64) -> u64 {
    (log2_h / PRIME_BITS as f64).floor().max(0.0) as u64
}

/// log₂ of the bound on the probability that k independent uniform primes in [2⁶¹, 2⁶²) are
/// all bad for a system with Hadamard exponent L: `k (log₂ ⌊L/61⌋ − 55)`, −∞ when no prime
/// can be bad, at most 0.
pub fn failure_log2(log2_h: f64, k: usize) -> f64 {
    let b = bad_prime_bound(log2_h);
    if b == 0 {
        return f64::NEG_INFINITY;
    }
    (k as f64 * ((b as f64).log2() - LOG2_PRIME_COUNT)).min(0.0)
}

/// A sparse row of residues: columns (any order, no repeats) and Montgomery forms of one
/// [`Field`] (zeros allowed: they are dropped).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ModRow {
    /// Columns.
    pub cols: Vec<usize>,
    /// Montgomery forms of the entries.
    pub vals: Vec<u64>,
}

impl ModRow {
    /// The residues of an integer row.
    pub fn from_int(row: &IntRow, field: &Field) -> ModRow {
        ModRow {
            cols: row.cols.clone(),
            vals: row.vals.iter().map(|v| field.from_bigint(v)).collect(),
        }
    }
}

/// The outcome of one modular elimination.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModRank {
    /// The prime.
    pub prime: u64,
    /// The rank modulo the prime (a lower bound of the rational rank).
    pub rank: usize,
    /// The non-pivot columns (original numbering, increasing): a minimal determining set of
    /// the kernel mod p, and of the rational kernel whenever the rank is the rational rank.
    pub free_columns: Vec<usize>,
    /// The rows (indices into the input, increasing) that were taken as pivots: `rank` rows
    /// independent modulo p, hence independent over ℚ (a non-zero minor mod p is a non-zero
    /// integer), spanning the row space whenever the rank is the rational rank.
    pub pivot_rows: Vec<usize>,
}

/// The rank of the residue `rows` (columns < `ncols`) modulo the prime of `field`, columns
/// taken in `order` (a permutation of 0..ncols; see the module documentation).
pub fn eliminate(rows: &[ModRow], ncols: usize, order: &[usize], field: &Field) -> ModRank {
    let mut e = Elimination::new(rows, ncols, order, *field);
    e.run(usize::MAX);
    e.finish()
}

/// [`eliminate`] in steps that can be spread over time (one column position a step), for a
/// caller that must stay responsive without threads (the editor in the browser).
#[derive(Debug, Clone)]
pub struct Elimination {
    field: Field,
    order: Vec<usize>,
    /// Rows left, as (position, value) sorted by position; emptied when used as a pivot.
    store: Vec<Vec<(u32, u64)>>,
    /// Input index of each stored row.
    input: Vec<usize>,
    /// The rows whose leading position is each position.
    bucket: Vec<Vec<u32>>,
    rank: usize,
    pivot_rows: Vec<usize>,
    free_pos: Vec<usize>,
    /// The next position to eliminate.
    pos: usize,
    buf: Vec<(u32, u64)>,
}

impl Elimination {
    /// Takes the rows (repeated columns summed, zero entries and rows dropped) in `order`.
    pub fn new(rows: &[ModRow], ncols: usize, order: &[usize], field: Field) -> Elimination {
        let mut pos_of = vec![0u32; ncols];
        for (pos, &c) in order.iter().enumerate() {
            pos_of[c] = pos as u32;
        }
        let mut store: Vec<Vec<(u32, u64)>> = Vec::with_capacity(rows.len());
        let mut input: Vec<usize> = Vec::with_capacity(rows.len());
        let mut bucket: Vec<Vec<u32>> = vec![Vec::new(); ncols];
        for (index, row) in rows.iter().enumerate() {
            let mut r: Vec<(u32, u64)> = row
                .cols
                .iter()
                .zip(&row.vals)
                .map(|(&c, &v)| (pos_of[c], v))
                .filter(|x| x.1 != 0)
                .collect();
            if r.is_empty() {
                continue;
            }
            r.sort_unstable_by_key(|x| x.0);
            // A repeated column is the sum of its entries.
            r.dedup_by(|later, kept| {
                if later.0 == kept.0 {
                    kept.1 = field.add(kept.1, later.1);
                    true
                } else {
                    false
                }
            });
            r.retain(|x| x.1 != 0);
            if r.is_empty() {
                continue;
            }
            bucket[r[0].0 as usize].push(store.len() as u32);
            store.push(r);
            input.push(index);
        }
        Elimination {
            field,
            order: order.to_vec(),
            store,
            input,
            bucket,
            rank: 0,
            pivot_rows: Vec::new(),
            free_pos: Vec::new(),
            pos: 0,
            buf: Vec::new(),
        }
    }

    /// How many column positions are done, of [`Self::total`].
    pub fn done(&self) -> usize {
        self.pos
    }

    /// The number of column positions.
    pub fn total(&self) -> usize {
        self.bucket.len()
    }

    /// Eliminates at most `steps` more column positions; true when all are done.
    pub fn run(&mut self, steps: usize) -> bool {
        let field = self.field;
        let end = self.pos.saturating_add(steps).min(self.bucket.len());
        while self.pos < end {
            let pos = self.pos;
            self.pos += 1;
            let ids = std::mem::take(&mut self.bucket[pos]);
            let store = &mut self.store;
            let Some(&best) = ids.iter().min_by_key(|&&i| store[i as usize].len()) else {
                self.free_pos.push(pos);
                continue;
            };
            self.rank += 1;
            self.pivot_rows.push(self.input[best as usize]);
            let mut piv = std::mem::take(&mut store[best as usize]);
            let inv = field.inv(piv[0].1).unwrap_or(0);
            for x in piv.iter_mut() {
                x.1 = field.mul(x.1, inv);
            }
            let buf = &mut self.buf;
            for &id in &ids {
                if id == best {
                    continue;
                }
                let row = std::mem::take(&mut store[id as usize]);
                let f = row[0].1;
                buf.clear();
                let (a, b) = (&row[1..], &piv[1..]);
                let (mut i, mut j) = (0, 0);
                while i < a.len() && j < b.len() {
                    let (pa, pb) = (a[i].0, b[j].0);
                    if pa < pb {
                        buf.push(a[i]);
                        i += 1;
                    } else if pb < pa {
                        buf.push((pb, field.sub(0, field.mul(f, b[j].1))));
                        j += 1;
                    } else {
                        let v = field.sub(a[i].1, field.mul(f, b[j].1));
                        if v != 0 {
                            buf.push((pa, v));
                        }
                        i += 1;
                        j += 1;
                    }
                }
                buf.extend_from_slice(&a[i..]);
                for x in &b[j..] {
                    buf.push((x.0, field.sub(0, field.mul(f, x.1))));
                }
                if let Some(&(lead, _)) = buf.first() {
                    self.bucket[lead as usize].push(id);
                    store[id as usize] = buf.clone();
                }
            }
        }
        self.pos >= self.bucket.len()
    }

    /// The outcome (the positions not yet done count as free: call after [`Self::run`]
    /// returned true).
    pub fn finish(self) -> ModRank {
        let mut free_columns: Vec<usize> = self
            .free_pos
            .into_iter()
            .chain(self.pos..self.bucket.len())
            .map(|p| self.order[p])
            .collect();
        free_columns.sort_unstable();
        let mut pivot_rows = self.pivot_rows;
        pivot_rows.sort_unstable();
        ModRank {
            prime: self.field.modulus(),
            rank: self.rank,
            free_columns,
            pivot_rows,
        }
    }
}

/// The fields of the given primes; each must be an odd prime below 2⁶² (else `Err(prime)`).
pub fn fields(primes: &[u64]) -> Result<Vec<Field>, u64> {
    primes
        .iter()
        .map(|&p| Field::new(p).filter(|_| is_prime(p)).ok_or(p))
        .collect()
}

/// For each field (in parallel): the rows that `rows_mod` builds for it, eliminated in
/// `order` ([`eliminate`]).
pub fn eliminate_many(
    fields: &[Field],
    ncols: usize,
    order: &[usize],
    rows_mod: impl Fn(&Field) -> Vec<ModRow> + Sync,
) -> Vec<ModRank> {
    fields
        .par_iter()
        .map(|f| eliminate(&rows_mod(f), ncols, order, f))
        .collect()
}

/// A column order for sparse elimination: geometric nested dissection of the unknowns at
/// positions `xy` coupled by `rows` (the columns of each row; see the module
/// documentation); the columns in `last` come at the very end, in the given order. Linear in
/// the number of row entries per level.
pub fn dissection_order(xy: &[[f64; 2]], rows: &[Vec<usize>], last: &[usize]) -> Vec<usize> {
    let n = xy.len();
    let mut col_rows: Vec<Vec<u32>> = vec![Vec::new(); n];
    for (i, row) in rows.iter().enumerate() {
        for &c in row {
            if c < n {
                col_rows[c].push(i as u32);
            }
        }
    }
    let mut is_last = vec![false; n];
    for &c in last {
        if c < n {
            is_last[c] = true;
        }
    }
    let set: Vec<usize> = (0..n).filter(|&c| !is_last[c]).collect();
    let mut d = Dissection {
        xy,
        col_rows: &col_rows,
        row_mark: vec![0; rows.len()],
        next_label: 1,
        out: Vec::with_capacity(n),
    };
    d.dissect(set);
    let mut out = d.out;
    for &c in last {
        if c < n && is_last[c] {
            is_last[c] = false;
            out.push(c);
        }
    }
    out
}

struct Dissection<'a> {
    xy: &'a [[f64; 2]],
    col_rows: &'a [Vec<u32>],
    row_mark: Vec<u32>,
    next_label: u32,
    out: Vec<usize>,
}

impl Dissection<'_> {
    fn dissect(&mut self, mut set: Vec<usize>) {
        const LEAF: usize = 48;
        if set.len() <= LEAF {
            set.sort_unstable();
            self.out.extend(set);
            return;
        }
        let xy = self.xy;
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for &c in &set {
            for d in 0..2 {
                lo[d] = lo[d].min(xy[c][d]);
                hi[d] = hi[d].max(xy[c][d]);
            }
        }
        let d = usize::from(hi[1] - lo[1] > hi[0] - lo[0]);
        let mid = set.len() / 2;
        set.select_nth_unstable_by(mid, |&a, &b| xy[a][d].total_cmp(&xy[b][d]).then(a.cmp(&b)));
        let right = set.split_off(mid);
        let left = set;
        let ll = self.next_label;
        self.next_label += 1;
        // Rows that touch the left half; their unknowns in the right half separate.
        for &c in &left {
            for &r in &self.col_rows[c] {
                self.row_mark[r as usize] = ll;
            }
        }
        let (sep, rest): (Vec<usize>, Vec<usize>) = right.into_iter().partition(|&c| {
            self.col_rows[c]
                .iter()
                .any(|&r| self.row_mark[r as usize] == ll)
        });
        self.dissect(left);
        self.dissect(rest);
        self.out.extend(sep);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_bigint::BigInt;

    #[test]
    fn montgomery_arithmetic_matches_u128_remainders() {
        let p = (1u64 << 61) + 15; // not necessarily prime: Field needs only an odd modulus
        let f = Field::new(p).unwrap();
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..2000 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let a = s % p;
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let b = s % p;
            let (ma, mb) = (f.from_u64(a), f.from_u64(b));
            assert_eq!(f.to_u64(ma), a);
            assert_eq!(f.to_u64(f.mul(ma, mb)), mulmod(a, b, p));
            assert_eq!(f.to_u64(f.sub(ma, mb)), (a + p - b) % p);
            assert_eq!(
                f.to_u64(f.add(ma, mb)),
                ((a as u128 + b as u128) % p as u128) as u64
            );
        }
        assert!(Field::new(4).is_none() && Field::new(1 << 62 | 1).is_none());
        assert_eq!(f.floor_log2(), 61);
        assert_eq!(Field::new(7).unwrap().floor_log2(), 2);
    }

    #[test]
    fn inverses_and_big_integers() {
        let p = 2_305_843_009_213_693_951u64; // 2⁶¹ − 1, a Mersenne prime
        assert!(is_prime(p));
        let f = Field::new(p).unwrap();
        for a in [1u64, 2, 3, 12345, p - 1, p / 3] {
            let ma = f.from_u64(a);
            let inv = f.inv(ma).unwrap();
            assert_eq!(f.to_u64(f.mul(ma, inv)), 1, "a = {a}");
        }
        assert_eq!(f.inv(0), None);
        // (2⁶¹ − 1)·k + 5 ≡ 5 and −7 ≡ p − 7.
        let big = BigInt::from(p) * BigInt::from(987_654_321u64) + 5;
        assert_eq!(f.to_u64(f.from_bigint(&big)), 5);
        assert_eq!(f.to_u64(f.from_bigint(&BigInt::from(-7))), p - 7);
        assert_eq!(f.to_u64(f.from_bigint(&-big)), p - 5);
    }

    #[test]
    fn primality_against_trial_division() {
        let trial = |n: u64| {
            n >= 2
                && (2..)
                    .take_while(|d| d * d <= n)
                    .all(|d| !n.is_multiple_of(d))
        };
        for n in 0..3000u64 {
            assert_eq!(is_prime(n), trial(n), "{n}");
        }
        for n in (1u64 << 32)..(1u64 << 32) + 300 {
            assert_eq!(is_prime(n), trial(n), "{n}");
        }
        // Strong pseudoprimes to several bases, and known primes near 2⁶².
        assert!(!is_prime(3_215_031_751));
        assert!(!is_prime(3_825_123_056_546_413_051));
        assert!(is_prime((1u64 << 62) - 57));
        assert!(is_prime((1u64 << 61) - 1));
        let p = random_prime();
        assert!(p >> 61 == 1 && trial_small_factors_free(p));
    }

    fn trial_small_factors_free(p: u64) -> bool {
        (2..10_000u64).all(|d| !p.is_multiple_of(d))
    }

    #[test]
    fn the_failure_bound_counts_primes_above_2_61() {
        assert_eq!(bad_prime_bound(60.9), 0);
        assert_eq!(failure_log2(60.9, 2), f64::NEG_INFINITY);
        assert_eq!(bad_prime_bound(122.0), 2);
        // B = 2¹⁰ bad primes at most: 2 primes fail with probability ≤ 2^{2(10 − 55)}.
        assert_eq!(failure_log2(61.0 * 1024.0, 2), -90.0);
        // A row (3, 4) has norm 5: log₂ 5 ≤ bound < log₂ 5 + 1.
        let row = IntRow {
            cols: vec![0, 1],
            vals: vec![BigInt::from(3), BigInt::from(4)],
        };
        let l = log2_hadamard(&[row]);
        assert!(l >= 5f64.log2() && l < 5f64.log2() + 1.0, "{l}");
    }

    #[test]
    fn modular_rank_of_a_matrix_with_a_bad_prime() {
        // [[1, 1], [1, 1 + p]] has determinant p: rank 2 over ℚ, 1 modulo p.
        let p = (1u64 << 61) - 1;
        let rows = [
            IntRow {
                cols: vec![0, 1],
                vals: vec![BigInt::from(1), BigInt::from(1)],
            },
            IntRow {
                cols: vec![0, 1],
                vals: vec![BigInt::from(1), BigInt::from(1) + BigInt::from(p)],
            },
        ];
        let q = (1u64 << 62) - 57;
        let fs = fields(&[p, q]).unwrap();
        let r = eliminate_many(&fs, 2, &[0, 1], |f| {
            rows.iter().map(|row| ModRow::from_int(row, f)).collect()
        });
        assert_eq!((r[0].rank, r[1].rank), (1, 2));
        assert_eq!(r[0].free_columns, vec![1]);
        assert!(r[1].free_columns.is_empty());
        assert_eq!(fields(&[p, 15]), Err(15));
        assert_eq!(fields(&[1 << 62 | 1]), Err(1 << 62 | 1));
    }
}
