//! `blossom dimension` (docs/FORMATS.md §6.6): the dimension of C^r splines of degree n over a
//! triangulation, by the rank of the C^r conditions on the exact coordinates
//! (`blossom::triangle::dimension`), beside Farin's counts and Schumaker's lower bound.
//!
//! Input `{"points": [[x, y], ...], "triangles": [[a, b, c], ...], "degree": n,
//! "smoothness": r}`. Every coordinate is taken exactly: a JSON number is the binary float it
//! denotes, a string ("12/5", "2.4") the rational it spells. Output `{"dimension": d,
//! "farin": f?, "lower_bound": b, ...}`: `farin` is Theorem 11 (simply connected) or
//! Corollary 12 (one hole) with the proven ρ(n, r) (null when neither applies);
//! `farin_printed` the same with our reading of the printed Theorem 6; `lower_bound` is
//! Schumaker's bound (null for a triangulation that is not simply connected, where it does
//! not hold); `notes` lists every disagreement with the exact dimension. `certainty` says
//! how the dimension is known, in words ("proof: exact rational elimination", "proof: rank
//! modulo 2 primes (…Schumaker's lower bound…)", or "exact with probability ≥ 1 − 2^-k …");
//! `proven` is whether it is a proof, `certainty_method` the short name and
//! `failure_probability_log2` the log₂ of the bound on the probability of a wrong dimension
//! (null for a proof).

use super::{CliError, timed, with_timing};
use crate::format::{FormatError, Num, TriangleIndices, parse, rational_to_f64};
use blossom::triangle::dimension::{DimensionReport, SplineSpace, check_exact_size};
use blossom::triangle::mesh::Triangulation;
use serde::Deserialize;
use serde_json::{Value, json};

/// The largest C^r system that `dimension` solves (the core's limit, one home for the
/// CLI and the editor; see [`blossom::triangle::dimension::MAX_EXACT_ORDINATES`] for the
/// measurements behind it). A larger space is refused, before any work, with
/// [`blossom::Error::TooLarge`] naming the size.
pub use blossom::triangle::dimension::MAX_EXACT_ORDINATES;

#[derive(Debug, Deserialize)]
struct Input {
    points: Vec<Vec<Num>>,
    triangles: Vec<TriangleIndices>,
    degree: usize,
    smoothness: usize,
}

/// Runs the subcommand on the JSON input `text`.
pub fn run(text: &str, repeat: Option<u32>) -> Result<Value, CliError> {
    let input: Input = parse(text)?;
    let mut pts = Vec::with_capacity(input.points.len());
    for (i, p) in input.points.iter().enumerate() {
        if p.len() != 2 {
            return Err(FormatError(format!(
                "points[{i}] has {} coordinates, expected 2",
                p.len()
            ))
            .into());
        }
        let x = p[0].to_rational();
        let y = p[1].to_rational();
        match (x, y) {
            (Some(x), Some(y)) => {
                // The computation is exact, but the output (the determining set's positions)
                // is f64: a coordinate beyond f64's range would come out as `null`.
                for (k, q) in [&x, &y].into_iter().enumerate() {
                    if !rational_to_f64(q).is_finite() {
                        return Err(FormatError(format!(
                            "points[{i}][{k}] is outside the range of f64 (about ±1.8e308), \
                             which the output positions use"
                        ))
                        .into());
                    }
                }
                pts.push([x, y])
            }
            _ => {
                return Err(
                    FormatError(format!("points[{i}] contains a non-finite number")).into(),
                );
            }
        }
    }
    // Checked before any work: the space itself allocates per local ordinate.
    check_exact_size(input.triangles.len(), input.degree)?;
    let triangles = input.triangles.iter().map(|t| t.0).collect();
    let mesh = Triangulation::new_exact(pts, triangles)?;
    let space = SplineSpace::new(mesh, input.degree, input.smoothness)?;
    let (rep, timing) = timed(repeat, || Ok::<_, CliError>(space.exact_report()?))?;
    Ok(with_timing(report_json(&space, &rep), timing))
}

fn report_json(space: &SplineSpace, rep: &DimensionReport) -> Value {
    let d = rep.dimension() as i64;
    let t = &rep.topology;
    let mut notes: Vec<String> = Vec::new();
    match rep.farin {
        Some(f) if f != d => notes.push(format!(
            "Farin's {} gives {f}, the exact dimension is {d}",
            rep.farin_formula
        )),
        None => notes.push(format!(
            "Farin's formulas do not apply ({})",
            rep.farin_formula
        )),
        _ => {}
    }
    if let (Some(fp), Some(f)) = (rep.farin_printed, rep.farin)
        && fp != f
    {
        notes.push(format!(
            "with the printed Theorem 6 (ρ = {:?}) Farin's formula gives {fp} (proven ρ = {})",
            rep.rho_printed, rep.rho
        ));
    }
    if !t.excluded_vertices.is_empty() {
        notes.push(format!(
            "vertices {:?} have a star that is a convex quadrilateral with both diagonals, \
             which Theorem 11 excludes",
            t.excluded_vertices
        ));
    }
    match rep.lower_bound {
        Some(b) if b != d => notes.push(format!(
            "Schumaker's lower bound {b} is below the exact dimension {d}"
        )),
        None => notes.push(
            "Schumaker's lower bound is given for simply connected triangulations only".into(),
        ),
        _ => {}
    }
    let abs = space.abscissae();
    json!({
        "dimension": d,
        "farin": rep.farin,
        "farin_formula": rep.farin_formula,
        "farin_printed": rep.farin_printed,
        "lower_bound": rep.lower_bound,
        "rho": rep.rho,
        "rho_printed": rep.rho_printed,
        "ordinates": rep.analysis.ordinates,
        "conditions": rep.analysis.conditions,
        "rank": rep.analysis.rank,
        "triangles": t.triangles,
        "interior_vertices": t.interior_vertices.len(),
        "boundary_vertices": t.boundary_vertices,
        "interior_edges": t.interior_edges,
        "slopes": t.interior_vertices.iter().zip(&t.slopes)
            .map(|(v, s)| json!({"vertex": v, "slopes": s})).collect::<Vec<_>>(),
        "determining_set": rep.analysis.determining_set.iter()
            .map(|&id| [abs[id].x, abs[id].y]).collect::<Vec<_>>(),
        "notes": notes,
        "certainty": rep.certainty().describe(),
        "certainty_method": rep.certainty().method(),
        "proven": rep.certainty().is_proof(),
        "failure_probability_log2": rep.certainty().failure_log2().filter(|x| x.is_finite()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clough_tocher_cell() {
        let text = r#"{"points": [[0,0],[1,0],[0,1],["1/3","1/3"]],
                       "triangles": [[0,1,3],[1,2,3],[2,0,3]], "degree": 6, "smoothness": 2}"#;
        let v = run(text, None).unwrap();
        assert_eq!(v["dimension"], 37);
        assert_eq!(v["farin"], 37);
        assert_eq!(v["lower_bound"], 37);
        assert_eq!(v["determining_set"].as_array().unwrap().len(), 37);
        assert_eq!(v["certainty"], "proof: exact rational elimination");
        assert_eq!(v["proven"], true);
        assert!(v["failure_probability_log2"].is_null());
        let v = run(text, Some(2)).unwrap();
        assert_eq!(v["timing"]["runs"], 2);
    }

    #[test]
    fn above_the_former_limit_the_modular_rank_says_how_it_is_exact() {
        // The Clough–Tocher cell at n = 45, r = 1: 3 · 1081 = 3243 local ordinates. By the
        // closed form: 3 + 3·(45 choose 2) = 2973, which Schumaker's bound also gives.
        let text = r#"{"points": [[0,0],[1,0],[0,1],["1/3","1/3"]],
                       "triangles": [[0,1,3],[1,2,3],[2,0,3]], "degree": 45, "smoothness": 1}"#;
        let v = run(text, None).unwrap();
        assert_eq!(v["dimension"], 2973);
        assert_eq!(v["lower_bound"], 2973);
        assert_eq!(v["proven"], true);
        assert_eq!(v["certainty_method"], "modular rank, proven");
        let c = v["certainty"].as_str().unwrap();
        assert!(
            c.starts_with("proof: rank modulo 2 primes") && c.contains("Schumaker"),
            "{c}"
        );
        assert!(v["failure_probability_log2"].is_null());
        assert_eq!(v["determining_set"].as_array().unwrap().len(), 2973);
    }

    #[test]
    fn morgan_scott_needs_exact_input() {
        let tris = "[[0,1,5],[1,2,3],[2,0,4],[0,5,4],[1,3,5],[2,4,3],[3,4,5]]";
        let exact = format!(
            r#"{{"points": [[0,0],[6,0],[0,6],["5/2","5/2"],[1,"5/2"],["5/2",1]],
                "triangles": {tris}, "degree": 2, "smoothness": 1}}"#
        );
        let v = run(&exact, None).unwrap();
        assert_eq!(v["dimension"], 7);
        assert_eq!(v["farin"], 6);
        assert!(!v["notes"].as_array().unwrap().is_empty());
    }

    #[test]
    fn the_exact_size_limit_is_named_and_checked_before_any_work() {
        let one = |n: usize| {
            format!(
                r#"{{"points": [[0,0],[1,0],[0,1]], "triangles": [[0,1,2]], "degree": {n},
                    "smoothness": 1}}"#
            )
        };
        // 76·77/2 = 2926 local ordinates: accepted (one triangle has no conditions).
        let v = run(&one(75), None).unwrap();
        assert_eq!(v["dimension"], 2926);
        // 632·633/2 = 200 028: refused, naming the limit.
        let e = run(&one(631), None).unwrap_err().to_string();
        assert!(
            e.contains("local ordinates 200028 exceeds the limit 200000"),
            "{e}"
        );
        // Many triangles of a small degree count too; an absurd degree is the degree limit.
        let tris: Vec<[usize; 3]> = vec![[0, 1, 2]; 20_001];
        let many = format!(
            r#"{{"points": [[0,0],[1,0],[0,1]], "triangles": {tris:?}, "degree": 3,
                "smoothness": 1}}"#
        );
        let e = run(&many, None).unwrap_err().to_string();
        assert!(
            e.contains("20001 triangle(s) of degree 3") && e.contains("200010"),
            "{e}"
        );
        let e = run(&one(5000), None).unwrap_err().to_string();
        assert!(
            e.contains("spline degree 5000 exceeds the limit 1000"),
            "{e}"
        );
    }

    #[test]
    fn bad_input_is_named() {
        let bad = |t: &str| run(t, None).unwrap_err().to_string();
        let e = bad(
            r#"{"points": [[0,0],[1,0],[0,1]], "triangles": [[0,1,7]], "degree": 2, "smoothness": 1}"#,
        );
        assert!(e.contains("index 7"), "{e}");
        let e = bad(
            r#"{"points": [[0,0],[1,1],[2,2]], "triangles": [[0,1,2]], "degree": 2, "smoothness": 1}"#,
        );
        assert!(e.contains("zero area"), "{e}");
        let e = bad(
            r#"{"points": [[0,0],[1,0],[0,1],[1,1]], "triangles": [[0,1,2],[0,1,3]], "degree": 2, "smoothness": 1}"#,
        );
        assert!(e.contains("overlap"), "{e}");
        let e = bad(
            r#"{"points": [[0,0],[1,0],[0,1]], "triangles": [[0,1,2]], "degree": 2, "smoothness": 3}"#,
        );
        assert!(e.contains("exceeds"), "{e}");
        let e = bad(r#"{"points": [[0,0],[1,0],[0,1]], "triangles": [[0,1,2]], "degree": 2}"#);
        assert!(e.contains("smoothness"), "{e}");
        let e = bad(
            r#"{"points": [[0,0,1],[1,0],[0,1]], "triangles": [[0,1,2]], "degree": 2, "smoothness": 1}"#,
        );
        assert!(e.contains("points[0]"), "{e}");
    }

    #[test]
    fn triangles_of_other_than_three_indices_are_shape_errors() {
        let text = r#"{"points": [[0, 0], [1, 0], [0, 1]], "triangles": [[0, 1, 2, 0]],
                       "degree": 2, "smoothness": 1}"#;
        let e = run(text, None).unwrap_err().to_string();
        assert!(
            e.starts_with("triangles[0] has 4 indices; a triangle has 3"),
            "{e}"
        );
        assert!(!e.contains("invalid JSON"), "{e}");
        crate::cli::corpus::check(
            &[
                "dimension_triangle_four_indices.json",
                "dimension_triangle_one_index.json",
                "dimension_path_triangle_two_indices.json",
                "dimension_path_triangle_string.json",
            ],
            |t| run(t, None),
        );
    }
}
