//! Shape bookkeeping shared by every composition algorithm: the composed degree
//! (Σ_d l_d)·N_j of Lasser's Theorems 1–4 in each inner direction j, checked against the
//! degree and size limits, and the match between the inner map's point dimension and the
//! outer map's number of parameters.

use super::InnerMap;
use crate::bernstein::check_degree;
use crate::tensor::net_size;
use crate::{Error, Result};

/// The composed degree (Σ_d l_d)·N_j per inner direction j, checked against the limits.
pub(crate) fn composed_degree(
    outer_degree: &[usize],
    inner_degree: &[usize],
) -> Result<Vec<usize>> {
    let r: usize = outer_degree.iter().sum();
    let deg: Vec<usize> = inner_degree.iter().map(|&n| r.saturating_mul(n)).collect();
    for (j, &d) in deg.iter().enumerate() {
        if d > crate::bernstein::MAX_DEGREE {
            check_degree(&format!("composed degree in inner direction {j}"), d)?;
        }
    }
    net_size(&deg)?;
    Ok(deg)
}

/// The inner map's points must have as many coordinates as the outer map has parameters.
pub(crate) fn check_shapes(outer_params: usize, inner: &InnerMap) -> Result<()> {
    if inner.dim() != outer_params {
        return Err(Error::Shape(format!(
            "the inner map has {}-dimensional points but the outer map has {} parameters",
            inner.dim(),
            outer_params
        )));
    }
    Ok(())
}
