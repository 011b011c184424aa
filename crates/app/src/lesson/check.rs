//! The tasks of lesson steps: conditions on the document that the editor checks against the
//! core while the student works, and the document edits (JSON-pointer assignments, RFC 6901)
//! that a lesson gives as their solution.
//!
//! Every check is computed, not compared with a stored answer: a composed curve through a
//! marked point is Lasser's Theorem 1 composition [`crate::document::compose::compose_curve`]
//! measured at its samples; an edge's continuity order is the attained order of Farin's
//! Theorem 5 conditions ([`blossom::triangle::continuity::check_continuity`], the editor's
//! badges).

use crate::document::Document;
use crate::picture::triangles::TriangleModel;
use blossom::glam::DVec3;
use serde::Deserialize;
use serde_json::Value;

/// A condition on the document (one of the keys below, with its arguments).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Check {
    /// The composed curve of domain curve `curve` passes within `tolerance` of `point`
    /// (world coordinates).
    PassesThrough {
        /// The domain curve.
        #[serde(default)]
        curve: usize,
        /// The marked point.
        point: [f64; 3],
        /// The distance allowed.
        tolerance: f64,
    },
    /// The teaching view shows stage `at_least` or later.
    TeachingStage {
        /// The stage.
        at_least: usize,
    },
    /// The teaching view shows the convex combination of B_R with R = `index`.
    Combination {
        /// R.
        index: usize,
    },
    /// Domain curve `curve` has degree `at_least` or more.
    CurveDegree {
        /// The domain curve.
        #[serde(default)]
        curve: usize,
        /// The degree N.
        at_least: usize,
    },
    /// Triangulation `triangulation` keeps its patches in S_n^r with r ≥ `at_least`.
    Smoothness {
        /// The triangulation.
        #[serde(default)]
        triangulation: usize,
        /// r.
        at_least: usize,
    },
    /// The patches of triangulation `triangulation` join with continuity order `at_least`
    /// or more across the interior edge between vertices `edge`.
    EdgeOrder {
        /// The triangulation.
        #[serde(default)]
        triangulation: usize,
        /// The edge's vertices.
        edge: [usize; 2],
        /// The order r.
        at_least: usize,
    },
}

/// What a check found.
#[derive(Debug, Clone, PartialEq)]
pub enum CheckResult {
    /// The condition holds; the text says what was measured.
    Done(String),
    /// Not yet; the text says how far off the document is.
    NotYet(String),
    /// The check does not apply to this document (a lesson error).
    Invalid(String),
}

impl CheckResult {
    /// Whether the condition holds.
    pub fn done(&self) -> bool {
        matches!(self, CheckResult::Done(_))
    }
}

fn verdict(ok: bool, text: String) -> CheckResult {
    if ok {
        CheckResult::Done(text)
    } else {
        CheckResult::NotYet(text)
    }
}

impl Check {
    /// Evaluates the condition on `doc`.
    pub fn evaluate(&self, doc: &Document) -> CheckResult {
        match self.measure(doc) {
            Ok(r) => r,
            Err(e) => CheckResult::Invalid(e),
        }
    }

    fn measure(&self, doc: &Document) -> Result<CheckResult, String> {
        Ok(match self {
            Check::PassesThrough {
                curve,
                point,
                tolerance,
            } => {
                let k = composed(doc, *curve)?;
                let p = DVec3::from_array(*point);
                let d = k
                    .samples
                    .windows(2)
                    .map(|s| segment_distance(p, s[0], s[1]))
                    .fold(f64::INFINITY, f64::min);
                verdict(
                    d <= *tolerance,
                    format!("the composed curve passes {d:.3} from the mark"),
                )
            }
            Check::TeachingStage { at_least } => {
                let s = doc.view.teaching.as_ref().map(|t| t.stage);
                match s {
                    None => CheckResult::NotYet("the teaching view is off".into()),
                    Some(s) => verdict(s >= *at_least, format!("stage {s}")),
                }
            }
            Check::Combination { index } => {
                let r = doc.view.teaching.as_ref().map(|t| t.combination);
                match r {
                    None => CheckResult::NotYet("the teaching view is off".into()),
                    Some(r) => verdict(
                        r == *index,
                        format!(
                            "B{} shown",
                            super::script(&r.to_string(), true).unwrap_or_else(|| r.to_string())
                        ),
                    ),
                }
            }
            Check::CurveDegree { curve, at_least } => {
                let n = doc
                    .curve_net(*curve)
                    .ok_or_else(|| format!("the scene has no domain curve {curve}"))?
                    .degree();
                verdict(n >= *at_least, format!("degree {n}"))
            }
            Check::Smoothness {
                triangulation,
                at_least,
            } => {
                let t = doc
                    .triangulations
                    .get(*triangulation)
                    .ok_or_else(|| format!("the scene has no triangulation {triangulation}"))?;
                verdict(t.smoothness >= *at_least, format!("r = {}", t.smoothness))
            }
            Check::EdgeOrder {
                triangulation,
                edge,
                at_least,
            } => {
                let order = edge_order(doc, *triangulation, *edge)?;
                let text = match order {
                    None => "the patches do not meet".to_string(),
                    Some(o) => format!(
                        "the patches join C{}",
                        super::script(&o.to_string(), false).unwrap_or_default()
                    ),
                };
                verdict(order.is_some_and(|o| o >= *at_least), text)
            }
        })
    }
}

/// The composed curve of domain curve `curve`.
pub(super) fn composed(
    doc: &Document,
    curve: usize,
) -> Result<crate::document::compose::ComposedCurve, String> {
    let c = doc
        .curves
        .get(curve)
        .ok_or_else(|| format!("the scene has no domain curve {curve}"))?;
    let s = doc
        .surface_net(c.surface)
        .ok_or_else(|| format!("domain curve {curve} is not on a tensor-product surface"))?;
    let cn = doc
        .curve_net(curve)
        .ok_or_else(|| format!("domain curve {curve} is not a curve net"))?;
    crate::document::compose::compose_curve(&s, &cn)
}

/// The attained continuity order across the interior edge `edge` of triangulation `t`.
pub(super) fn edge_order(
    doc: &Document,
    t: usize,
    edge: [usize; 2],
) -> Result<Option<usize>, String> {
    let tri = doc
        .triangulations
        .get(t)
        .ok_or_else(|| format!("the scene has no triangulation {t}"))?;
    let model = TriangleModel::new(tri).map_err(|e| e.to_string())?;
    let want = [edge[0].min(edge[1]), edge[0].max(edge[1])];
    model
        .badges()
        .into_iter()
        .find(|b| b.edge == want)
        .map(|b| b.report.order)
        .ok_or_else(|| {
            format!(
                "triangulation {t} has no interior edge {}–{} with patches on both sides",
                edge[0], edge[1]
            )
        })
}

fn segment_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let t = if ab.length_squared() > 0.0 {
        ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + ab * t - p).length()
}

/// One edit of the document: the value at JSON pointer `path` (RFC 6901, e.g.
/// `/curves/0/object/points/1`) becomes `value`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Patch {
    /// Where, as a JSON pointer into the document.
    pub path: String,
    /// The new value.
    pub value: Value,
}

/// `doc` with `patches` applied in turn; the result must still be a valid document.
pub fn apply_patches(doc: &Document, patches: &[Patch]) -> Result<Document, String> {
    let mut v: Value = serde_json::from_str(&doc.to_json()).map_err(|e| e.to_string())?;
    for p in patches {
        let slot = v
            .pointer_mut(&p.path)
            .ok_or_else(|| format!("the document has no \"{}\"", p.path))?;
        *slot = p.value.clone();
    }
    Document::from_json(&v.to_string()).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn a_passes_through_check_measures_the_composed_curve() {
        let doc = Document::default_scene();
        let k = composed(&doc, 0).unwrap();
        let on = k.samples[37];
        let near = Check::PassesThrough {
            curve: 0,
            point: on.to_array(),
            tolerance: 1e-9,
        };
        assert!(near.evaluate(&doc).done());
        let off = Check::PassesThrough {
            curve: 0,
            point: (on + DVec3::Z).to_array(),
            tolerance: 0.5,
        };
        assert!(matches!(off.evaluate(&doc), CheckResult::NotYet(_)));
        let none = Check::PassesThrough {
            curve: 9,
            point: [0.0; 3],
            tolerance: 0.1,
        };
        assert!(matches!(none.evaluate(&doc), CheckResult::Invalid(_)));
    }

    #[test]
    fn patches_edit_the_document_and_name_a_missing_path() {
        let doc = Document::default_scene();
        let p = Patch {
            path: "/title".into(),
            value: json!("changed"),
        };
        assert_eq!(apply_patches(&doc, &[p]).unwrap().title, "changed");
        let bad = Patch {
            path: "/curves/7/object".into(),
            value: json!(1),
        };
        assert!(
            apply_patches(&doc, &[bad])
                .unwrap_err()
                .contains("/curves/7")
        );
    }
}
