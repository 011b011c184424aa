//! `blossom join` (docs/FORMATS.md §6.4): the C^r neighbour of a Bézier triangle across its edge P1P2
//! (Farin 1980, Theorem 5; `blossom::triangle::join`).
//!
//! Input `{"patch": <triangle with domain>, "opposite": [x, y], "r": r}`; output
//! `{"result": <triangle over (P1, P2, P4)>, "determined": [bool, ...]}` with the free
//! ordinates filled with the polynomial's own extension, plus `"u0"` (the barycentric
//! coordinates of P4 in the patch's domain), `"free"` (their number, (n−r)(n−r+1)/2) and `"r"`.
//! A rational patch (with `"weights"`) is joined in homogeneous form, and the result carries
//! the neighbour's weights. Scalar ordinates may be written `z` or `[z]`; the result uses the
//! form of the input's first ordinate.

use super::{CliError, timed, with_timing};
use crate::document::objects;
use crate::format::{FormatError, Num, OrdinateJson, TriangleJson, nums_f64, parse, rows_f64};
use blossom::glam::{DVec2, DVec3, DVec4};
use blossom::point::{Hom, Point};
use blossom::triangle::join::{FreeOrdinates, join_at};
use blossom::triangle::{Domain, TrianglePatch};
use serde::Deserialize;
use serde_json::{Value, json};

#[derive(Debug, Deserialize)]
struct Input {
    patch: TriangleJson,
    opposite: Vec<Num>,
    r: usize,
}

/// Runs the subcommand on the JSON input `text`.
pub fn run(text: &str, repeat: Option<u32>) -> Result<Value, CliError> {
    let input: Input = parse(text)?;
    let tri = &input.patch;
    let domain = objects::given_domain("patch", tri)?
        .ok_or_else(|| FormatError("patch: a join needs the field \"domain\"".into()))?;
    let o = nums_f64("opposite", &input.opposite)?;
    if o.len() != 2 {
        return Err(FormatError(format!(
            "opposite: expected [x, y], got {} numbers",
            o.len()
        ))
        .into());
    }
    let p4 = DVec2::new(o[0], o[1]);
    let rows: Vec<Vec<Num>> = tri.points.iter().map(OrdinateJson::coords).collect();
    let dim = rows.first().map_or(1, Vec::len);
    let coords = rows_f64("patch.points", &rows, Some(dim))?;
    let scalar_style = matches!(tri.points.first(), Some(OrdinateJson::Scalar(_)));
    let weights = objects::weights("patch", &tri.weights)?;
    if let Some(w) = &weights
        && w.len() != coords.len()
    {
        return Err(FormatError(format!(
            "patch.weights: expected {} entries (one per ordinate), got {}",
            coords.len(),
            w.len()
        ))
        .into());
    }
    let job = Job {
        n: tri.degree,
        coords,
        weights,
        domain,
        p4,
        r: input.r,
    };
    let (out, timing) = timed(repeat, || match dim {
        1 => job.run::<f64>(),
        2 => job.run::<DVec2>(),
        3 => job.run::<DVec3>(),
        4 => job.run::<DVec4>(),
        _ => Err(CliError::Input(FormatError(format!(
            "patch.points: ordinates with {dim} coordinates are not supported (1 to 4)"
        )))),
    })?;
    let (points, weights, determined, u0, free) = out;
    // Huge (finite) ordinates can overflow f64 in the join; refuse rather than print `null`.
    let bad_point = points.iter().position(|c| c.iter().any(|x| !x.is_finite()));
    let bad_weight = weights
        .as_ref()
        .and_then(|w| w.iter().position(|x| !x.is_finite()));
    if let Some(k) = bad_point.or(bad_weight) {
        return Err(FormatError(format!(
            "the join overflows: neighbour ordinate {k} is not finite \
             (scale the patch's ordinates or weights down)"
        ))
        .into());
    }
    let points: Vec<OrdinateJson> = points
        .into_iter()
        .map(|c| {
            if scalar_style && c.len() == 1 {
                OrdinateJson::Scalar(Num::Float(c[0]))
            } else {
                OrdinateJson::Point(c.into_iter().map(Num::Float).collect())
            }
        })
        .collect();
    let [p1, p2, _] = domain.vertices();
    let result = TriangleJson {
        degree: tri.degree,
        domain: Some(
            [p1, p2, p4]
                .iter()
                .map(|p| vec![Num::Float(p.x), Num::Float(p.y)])
                .collect(),
        ),
        points,
        weights: weights.map(|w| w.into_iter().map(Num::Float).collect()),
    };
    let mut result = serde_json::to_value(&result).map_err(|e| FormatError(e.to_string()))?;
    if let Some(obj) = result.as_object_mut() {
        obj.insert("type".into(), json!("triangle"));
    }
    Ok(with_timing(
        json!({
            "result": result,
            "determined": determined,
            "u0": [u0.x, u0.y, u0.z],
            "free": free,
            "r": input.r,
        }),
        timing,
    ))
}

type Output = (Vec<Vec<f64>>, Option<Vec<f64>>, Vec<bool>, DVec3, usize);

struct Job {
    n: usize,
    coords: Vec<Vec<f64>>,
    weights: Option<Vec<f64>>,
    domain: Domain,
    p4: DVec2,
    r: usize,
}

impl Job {
    fn run<P: Point>(&self) -> Result<Output, CliError> {
        let pts: Vec<P> = self.coords.iter().map(|c| P::from_coords(c)).collect();
        match &self.weights {
            None => {
                let patch = TrianglePatch::with_domain(self.n, pts, self.domain)?;
                let j = join_at(&patch, self.p4, self.r, FreeOrdinates::Extension)?;
                let free = j.free_count();
                let pts = j.patch.points().iter().map(Point::coords).collect();
                Ok((pts, None, j.determined, j.u0, free))
            }
            Some(w) => {
                if let Some((i, x)) = w.iter().enumerate().find(|(_, x)| **x <= 0.0) {
                    return Err(blossom::Error::Weight(format!(
                        "patch.weights[{i}] = {x}: weights must be positive"
                    ))
                    .into());
                }
                let hom: Vec<Hom<P>> = pts.iter().zip(w).map(|(p, &wi)| Hom::new(*p, wi)).collect();
                let patch = TrianglePatch::with_domain(self.n, hom, self.domain)?;
                let j = join_at(&patch, self.p4, self.r, FreeOrdinates::Extension)?;
                let free = j.free_count();
                let mut ws = Vec::with_capacity(j.patch.points().len());
                let mut pts = Vec::with_capacity(j.patch.points().len());
                for (i, h) in j.patch.points().iter().enumerate() {
                    if h.w <= 0.0 {
                        return Err(blossom::Error::Weight(format!(
                            "the neighbour's weight {i} is {} (the weight function changes sign \
                             across the edge): no rational neighbour in positive form",
                            h.w
                        ))
                        .into());
                    }
                    ws.push(h.w);
                    pts.push(h.project().coords());
                }
                Ok((pts, Some(ws), j.determined, j.u0, free))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn example3_join_by_cli() {
        let text = r#"{"patch": {"type":"triangle","degree":1,"domain":[[0,0],[2,0],[1,2]],
                       "points":[0, 1, 2]}, "opposite": [5, -2], "r": 1}"#;
        let v = run(text, None).unwrap();
        assert_eq!(v["determined"], json!([true, true, true]));
        let u0: Vec<f64> = v["u0"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(u0, vec![-1.0, 3.0, -1.0]);
        // A plane continues as itself: value at P4 = −0 + 3·1 − 2 = 1.
        assert_eq!(v["result"]["points"][2].as_f64().unwrap(), 1.0);
        assert_eq!(v["result"]["type"], "triangle");
        let v = run(text, Some(3)).unwrap();
        assert_eq!(v["timing"]["runs"], 3);
    }

    #[test]
    fn cli_errors_name_the_problem() {
        let bad = |t: &str| run(t, None).unwrap_err().to_string();
        let e = bad(r#"{"patch": {"degree":1,"points":[0,1,2]}, "opposite":[1,-1], "r":1}"#);
        assert!(e.contains("domain"), "{e}");
        let e = bad(
            r#"{"patch": {"degree":1,"domain":[[0,0],[2,0],[1,2]],"points":[0,1,2]},
                "opposite":[4,0], "r":1}"#,
        );
        assert!(e.contains("singular"), "{e}");
        let e = bad(
            r#"{"patch": {"degree":1,"domain":[[0,0],[2,0],[1,2]],"points":[0,1,2]},
                "opposite":[1,-1], "r":2}"#,
        );
        assert!(e.contains("exceeds"), "{e}");
        let e = bad(
            r#"{"patch": {"degree":1,"domain":[[0,0],[2,0],[1,2]],"points":[0,1]},
                "opposite":[1,-1], "r":1}"#,
        );
        assert!(e.contains("expected 3"), "{e}");
        let e = bad(
            r#"{"patch": {"degree":1,"domain":[[0,0],[1,1],[2,2]],"points":[0,1,2]},
                "opposite":[1,-1], "r":1}"#,
        );
        assert!(e.contains("degenerate"), "{e}");
    }

    #[test]
    fn rational_and_point_patches() {
        let text = r#"{"patch": {"degree":1,"domain":[[0,0],[1,0],[0,1]],
                       "points":[[0,0,0],[1,0,0],[0,1,1]], "weights":[1,1,1]},
                       "opposite":[1,-1], "r":0}"#;
        let v = run(text, None).unwrap();
        assert_eq!(v["result"]["weights"].as_array().unwrap().len(), 3);
        assert_eq!(v["result"]["points"][0], json!([0.0, 0.0, 0.0]));
        assert_eq!(v["free"], 1);
    }
}
