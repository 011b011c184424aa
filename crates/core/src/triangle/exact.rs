//! Exact linear algebra over the rationals for spline dimensions (Farin 1980 §V).
//!
//! [`Echelon`] is a fraction-free sparse Gaussian elimination: each row is scaled to
//! coprime integers (BigInt), and a new row is reduced against the stored pivot rows by
//! `row ← a·row − b·pivot` (a, b the leading coefficients) followed by division by the content
//! (the gcd of the entries), so numbers stay as small as the data allow and nothing is ever
//! rounded. Rows are inserted one by one; a row that reduces to zero is dependent. The pivot
//! column of each stored row is its leading (smallest) column, so the set of pivot columns is
//! that of the reduced row echelon form — canonical for the column order — and the other
//! columns form a minimal determining set of the kernel (free variables).

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use std::collections::HashMap;

/// A sparse row: strictly increasing columns with non-zero integer entries.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IntRow {
    /// Columns, increasing.
    pub cols: Vec<usize>,
    /// Entries, non-zero.
    pub vals: Vec<BigInt>,
}

impl IntRow {
    /// A primitive integer row (coprime entries, positive leading entry) proportional to the
    /// rational row `entries` (any order; repeated columns are summed; zeros dropped).
    pub fn from_rational(entries: &[(usize, BigRational)]) -> IntRow {
        let lcm = entries
            .iter()
            .fold(BigInt::one(), |acc, x| acc.lcm(x.1.denom()));
        IntRow::from_integers(
            entries
                .iter()
                .map(|(c, v)| (*c, v.numer() * (&lcm / v.denom())))
                .collect(),
        )
    }

    /// The primitive integer row proportional to the integer row `entries` (any order;
    /// repeated columns are summed; zeros dropped).
    pub fn from_integers(mut entries: Vec<(usize, BigInt)>) -> IntRow {
        entries.sort_by_key(|x| x.0);
        let mut merged: Vec<(usize, BigInt)> = Vec::with_capacity(entries.len());
        for (c, v) in entries {
            match merged.last_mut() {
                Some(last) if last.0 == c => last.1 += v,
                _ => merged.push((c, v)),
            }
        }
        merged.retain(|x| !x.1.is_zero());
        let (cols, vals) = merged.into_iter().unzip();
        let mut row = IntRow { cols, vals };
        row.normalize();
        row
    }

    /// Whether the row is zero.
    pub fn is_zero(&self) -> bool {
        self.cols.is_empty()
    }

    /// Divides by the content and makes the leading entry positive.
    fn normalize(&mut self) {
        if self.vals.is_empty() {
            return;
        }
        let mut g = BigInt::zero();
        for v in &self.vals {
            g = g.gcd(v);
            if g.is_one() {
                break;
            }
        }
        if self.vals[0].is_negative() {
            g = -g;
        }
        if !g.is_one() {
            for v in &mut self.vals {
                *v /= &g;
            }
        }
    }

    /// `a·self − b·other`, zeros dropped.
    fn combine(&self, a: &BigInt, other: &IntRow, b: &BigInt) -> IntRow {
        let mut out = IntRow {
            cols: Vec::with_capacity(self.cols.len() + other.cols.len()),
            vals: Vec::with_capacity(self.cols.len() + other.cols.len()),
        };
        let (mut i, mut j) = (0, 0);
        while i < self.cols.len() || j < other.cols.len() {
            let ci = self.cols.get(i).copied().unwrap_or(usize::MAX);
            let cj = other.cols.get(j).copied().unwrap_or(usize::MAX);
            let (c, v) = if ci < cj {
                i += 1;
                (ci, a * &self.vals[i - 1])
            } else if cj < ci {
                j += 1;
                (cj, -(b * &other.vals[j - 1]))
            } else {
                i += 1;
                j += 1;
                (ci, a * &self.vals[i - 1] - b * &other.vals[j - 1])
            };
            if !v.is_zero() {
                out.cols.push(c);
                out.vals.push(v);
            }
        }
        out
    }
}

/// A row being inserted into an [`Echelon`] step by step ([`Echelon::begin`]).
#[derive(Debug, Clone)]
pub struct PendingRow {
    id: usize,
    row: IntRow,
}

/// An incrementally built row echelon form over ℚ (see the module documentation).
#[derive(Debug, Clone, Default)]
pub struct Echelon {
    ncols: usize,
    pivots: HashMap<usize, IntRow>,
    inserted: usize,
    independent: Vec<usize>,
}

impl Echelon {
    /// An empty echelon form for rows with `ncols` columns.
    pub fn new(ncols: usize) -> Self {
        Echelon {
            ncols,
            ..Default::default()
        }
    }

    /// Reduces `row` against the stored pivots; stores it and returns `true` when it is
    /// independent of the rows inserted so far.
    pub fn insert(&mut self, row: IntRow) -> bool {
        let mut pending = self.begin(row);
        loop {
            if let Some(independent) = self.step(&mut pending) {
                return independent;
            }
        }
    }

    /// Starts inserting `row`, to be reduced by [`Self::step`] (an insertion spread over
    /// time; the rows must be finished one after the other, in the order they were begun).
    pub fn begin(&mut self, row: IntRow) -> PendingRow {
        let id = self.inserted;
        self.inserted += 1;
        let mut row = row;
        row.normalize();
        PendingRow { id, row }
    }

    /// One reduction of a pending row by the pivot of its leading column; `Some(true)` when
    /// it became a new pivot (independent), `Some(false)` when it reduced to zero, `None`
    /// while it is not done.
    pub fn step(&mut self, pending: &mut PendingRow) -> Option<bool> {
        let Some(&lead) = pending.row.cols.first() else {
            return Some(false);
        };
        match self.pivots.get(&lead) {
            None => {
                self.pivots.insert(lead, std::mem::take(&mut pending.row));
                self.independent.push(pending.id);
                Some(true)
            }
            Some(p) => {
                let g = p.vals[0].gcd(&pending.row.vals[0]);
                let a = &p.vals[0] / &g;
                let b = &pending.row.vals[0] / &g;
                pending.row = pending.row.combine(&a, p, &b);
                pending.row.normalize();
                if pending.row.cols.is_empty() {
                    Some(false)
                } else {
                    None
                }
            }
        }
    }

    /// Inserts a rational row (see [`IntRow::from_rational`]).
    pub fn insert_rational(&mut self, entries: &[(usize, BigRational)]) -> bool {
        self.insert(IntRow::from_rational(entries))
    }

    /// The rank of the rows inserted so far.
    pub fn rank(&self) -> usize {
        self.pivots.len()
    }

    /// The number of columns.
    pub fn ncols(&self) -> usize {
        self.ncols
    }

    /// The positions (in insertion order, counting from 0) of the rows that were independent
    /// of their predecessors: a maximal independent subset of the rows.
    pub fn independent_rows(&self) -> &[usize] {
        &self.independent
    }

    /// The pivot columns, increasing.
    pub fn pivot_columns(&self) -> Vec<usize> {
        let mut p: Vec<usize> = self.pivots.keys().copied().collect();
        p.sort_unstable();
        p
    }

    /// The non-pivot columns, increasing: the free variables of the kernel, a minimal
    /// determining set (any values there extend uniquely to a kernel vector).
    pub fn free_columns(&self) -> Vec<usize> {
        (0..self.ncols)
            .filter(|c| !self.pivots.contains_key(c))
            .collect()
    }

    /// The kernel vector with the given values on the free columns (`free_values[i]` for
    /// `free_columns()[i]`), by back substitution in exact arithmetic.
    pub fn kernel_vector(&self, free_values: &[BigRational]) -> Vec<BigRational> {
        let mut x = vec![BigRational::zero(); self.ncols];
        for (c, v) in self.free_columns().into_iter().zip(free_values) {
            x[c] = v.clone();
        }
        let mut piv = self.pivot_columns();
        piv.reverse();
        for c in piv {
            let row = &self.pivots[&c];
            let mut s = BigRational::zero();
            for (col, val) in row.cols.iter().zip(&row.vals).skip(1) {
                if !x[*col].is_zero() {
                    s += &x[*col] * BigRational::from_integer(val.clone());
                }
            }
            x[c] = -s / BigRational::from_integer(row.vals[0].clone());
        }
        x
    }

    /// A basis of the kernel: one vector per free column (1 there, 0 on the other free
    /// columns).
    pub fn kernel_basis(&self) -> Vec<Vec<BigRational>> {
        let nf = self.free_columns().len();
        (0..nf)
            .map(|i| {
                let v: Vec<BigRational> = (0..nf)
                    .map(|j| {
                        if i == j {
                            BigRational::one()
                        } else {
                            BigRational::zero()
                        }
                    })
                    .collect();
                self.kernel_vector(&v)
            })
            .collect()
    }
}

/// The exact rank of a list of sparse rational rows with `ncols` columns.
pub fn rank(rows: &[Vec<(usize, BigRational)>], ncols: usize) -> usize {
    let mut e = Echelon::new(ncols);
    for r in rows {
        e.insert_rational(r);
    }
    e.rank()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(a: i64, b: i64) -> BigRational {
        BigRational::new(a.into(), b.into())
    }

    /// Rank by plain dense rational elimination, the independent reference.
    fn dense_rank(m: &[Vec<BigRational>]) -> usize {
        let mut a = m.to_vec();
        let (rows, cols) = (a.len(), a.first().map_or(0, |r| r.len()));
        let mut rank = 0;
        for c in 0..cols {
            let Some(p) = (rank..rows).find(|&r| !a[r][c].is_zero()) else {
                continue;
            };
            a.swap(rank, p);
            for r in 0..rows {
                if r != rank && !a[r][c].is_zero() {
                    let f = &a[r][c] / &a[rank][c];
                    for k in 0..cols {
                        let t = &f * &a[rank][k];
                        a[r][k] -= t;
                    }
                }
            }
            rank += 1;
        }
        rank
    }

    #[test]
    fn rank_and_kernel_of_small_matrices() {
        // Row 3 = row 1 + 2·row 2.
        let m = vec![
            vec![q(1, 2), q(1, 3), q(0, 1), q(1, 1)],
            vec![q(0, 1), q(2, 1), q(-1, 7), q(0, 1)],
            vec![q(1, 2), q(13, 3), q(-2, 7), q(1, 1)],
        ];
        let sparse: Vec<Vec<(usize, BigRational)>> = m
            .iter()
            .map(|r| r.iter().cloned().enumerate().collect())
            .collect();
        assert_eq!(rank(&sparse, 4), 2);
        assert_eq!(dense_rank(&m), 2);
        let mut e = Echelon::new(4);
        for r in &sparse {
            e.insert_rational(r);
        }
        assert_eq!(e.independent_rows(), &[0, 1]);
        assert_eq!(e.pivot_columns(), vec![0, 1]);
        assert_eq!(e.free_columns(), vec![2, 3]);
        for k in e.kernel_basis() {
            for row in &m {
                let s: BigRational = row.iter().zip(&k).map(|(a, b)| a * b).sum();
                assert!(s.is_zero());
            }
        }
    }

    #[test]
    fn pseudo_random_matrices_match_dense_elimination() {
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 33) % 7) as i64 - 3
        };
        for trial in 0..30 {
            let (rows, cols) = (3 + trial % 5, 2 + (trial * 3) % 7);
            let mut m: Vec<Vec<BigRational>> = (0..rows)
                .map(|_| (0..cols).map(|_| q(next(), 1 + (next().abs()))).collect())
                .collect();
            // Make some rows dependent.
            if rows > 2 {
                let (a, b) = (m[0].clone(), m[1].clone());
                m[rows - 1] = a.iter().zip(&b).map(|(x, y)| x * q(2, 3) - y).collect();
            }
            let sparse: Vec<Vec<(usize, BigRational)>> = m
                .iter()
                .map(|r| r.iter().cloned().enumerate().collect())
                .collect();
            assert_eq!(rank(&sparse, cols), dense_rank(&m), "trial {trial}");
        }
    }
}
