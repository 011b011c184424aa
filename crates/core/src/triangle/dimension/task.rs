//! The exact analysis of a spline space ([`SplineSpace::analyze`]) done in steps, so that a
//! caller without threads (the editor in the browser) can spread it over frames and stay
//! responsive.
//!
//! The steps are those of `analyze`, in the same order and with the same arithmetic: up to
//! [`super::RATIONAL_ORDINATES`] local ordinates, fraction-free rational elimination, one
//! reduction of a row by a pivot per unit of work; above, the rank modulo [`super::PRIMES`] random primes,
//! one column position of the sparse elimination ([`modular::Elimination`]) per unit, prime
//! after prime (sequentially, where `analyze` runs the primes in parallel); then, when that
//! is no proof and the space has at most [`super::PROOF_ORDINATES`] local ordinates, the
//! rational elimination after all. The result equals `analyze`'s (the tests compare them on
//! every kind of case).

use super::modular::{self, Elimination, ModRank};
use super::{Analysis, ModularSetup, PRIMES, PROOF_ORDINATES, RATIONAL_ORDINATES, SplineSpace};
use crate::triangle::exact::{Echelon, IntRow, PendingRow};

/// [`SplineSpace::analyze`] in steps: [`Self::advance`] until it returns the analysis.
#[derive(Debug, Clone)]
pub struct AnalysisTask {
    space: SplineSpace,
    stage: Stage,
}

#[derive(Debug, Clone)]
enum Stage {
    Rational {
        col_of: Vec<usize>,
        rows: Vec<IntRow>,
        /// Rows begun so far (the last one may still be pending).
        next: usize,
        pending: Option<PendingRow>,
        ech: Echelon,
    },
    Modular {
        setup: ModularSetup,
        fields: Vec<modular::Field>,
        current: Box<Elimination>,
        results: Vec<ModRank>,
    },
    Done(Box<Analysis>),
}

impl AnalysisTask {
    pub(super) fn new(space: SplineSpace) -> AnalysisTask {
        let stage = if space.local_ordinates() <= RATIONAL_ORDINATES {
            Self::rational_stage(&space)
        } else {
            let fields: Vec<modular::Field> = (0..PRIMES.max(1))
                .filter_map(|_| modular::Field::new(modular::random_prime()))
                .collect();
            let setup = space.modular_setup();
            let current = Box::new(space.modular_elimination(&setup, fields[0]));
            Stage::Modular {
                setup,
                fields,
                current,
                results: Vec::new(),
            }
        };
        AnalysisTask { space, stage }
    }

    fn rational_stage(space: &SplineSpace) -> Stage {
        let (col_of, rows) = space.rational_rows();
        Stage::Rational {
            col_of,
            rows,
            next: 0,
            pending: None,
            ech: Echelon::new(space.count),
        }
    }

    /// The space being analysed.
    pub fn space(&self) -> &SplineSpace {
        &self.space
    }

    /// Does at most `work` more units (a reduction of a row by a pivot in the rational
    /// elimination, a column position of a modular one); the analysis once it is complete
    /// (then again on every call).
    pub fn advance(&mut self, work: usize) -> Option<Analysis> {
        let mut left = work.max(1);
        while left > 0 {
            let next = match &mut self.stage {
                Stage::Done(a) => return Some((**a).clone()),
                Stage::Rational {
                    col_of,
                    rows,
                    next,
                    pending,
                    ech,
                } => {
                    // One unit: one reduction of the pending row by a pivot.
                    while left > 0 {
                        left -= 1;
                        let p = match pending {
                            Some(p) => p,
                            None if *next < rows.len() => {
                                *next += 1;
                                pending.insert(ech.begin(rows[*next - 1].clone()))
                            }
                            None => break,
                        };
                        if ech.step(p).is_some() {
                            *pending = None;
                        }
                    }
                    if pending.is_some() || *next < rows.len() {
                        return None;
                    }
                    let ech = std::mem::take(ech);
                    let a = self
                        .space
                        .rational_conclusion(ech, std::mem::take(col_of), rows.len());
                    Stage::Done(Box::new(a))
                }
                Stage::Modular {
                    setup,
                    fields,
                    current,
                    results,
                } => {
                    let before = current.done();
                    let finished = current.run(left);
                    left = left.saturating_sub((current.done() - before).max(1));
                    if !finished {
                        return None;
                    }
                    let e = std::mem::replace(
                        current,
                        Box::new(Elimination::new(&[], 0, &[], fields[0])),
                    );
                    results.push(e.finish());
                    if let Some(&f) = fields.get(results.len()) {
                        **current = self.space.modular_elimination(setup, f);
                        continue;
                    }
                    let m = self.space.modular_conclusion(
                        &setup.edges,
                        setup.columns.len(),
                        fields,
                        std::mem::take(results),
                        true,
                    );
                    if m.certainty.is_proof() || self.space.local_ordinates() > PROOF_ORDINATES {
                        Stage::Done(Box::new(m))
                    } else {
                        Self::rational_stage(&self.space)
                    }
                }
            };
            self.stage = next;
        }
        match &self.stage {
            Stage::Done(a) => Some((**a).clone()),
            _ => None,
        }
    }

    /// (units done, units known so far) of the current stage: for a progress line.
    pub fn progress(&self) -> (usize, usize) {
        match &self.stage {
            Stage::Rational { rows, next, .. } => (next.saturating_sub(1), rows.len()),
            Stage::Modular {
                fields,
                current,
                results,
                ..
            } => {
                let per = current.total();
                (
                    results.len() * per + current.done(),
                    fields.len().max(1) * per,
                )
            }
            Stage::Done(_) => (1, 1),
        }
    }
}
