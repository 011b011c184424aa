//! The command-line examples of the README (`assets/cli/*.json`) run and give the results the
//! papers predict: Lasser's Example 1 (a line in a biquadratic surface is a quartic whose end
//! points are F(K(0)), F(K(1))), Farin's Example 3 (u0 = (−1, 3, −1)), dim τ_3^1 = 12 on the
//! Clough–Tocher split (Farin Theorem 6), cubic precision of C¹ Clough–Tocher, and Lasser's
//! Theorem 6 knot multiplicity N(l+m) − e.

use blossom::glam::DVec3;
use blossom::tensor::TensorNet;
use blossom_app::cli::{CliCommand, Common, run_command};
use serde_json::Value;
use std::path::PathBuf;

fn run(kind: fn(Common) -> CliCommand, name: &str) -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../assets/cli")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let cmd = kind(Common {
        file: path,
        repeat: None,
    });
    run_command(&cmd, &text).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

#[test]
fn lasser_example1_line_in_biquadratic_surface() {
    let out = run(CliCommand::Compose, "compose-example1.json");
    let pts = out["result"]["points"].as_array().unwrap();
    assert_eq!(out["result"]["degree"][0], 4);
    assert_eq!(pts.len(), 5);
    // End points: the surface evaluated independently at the line's end points.
    let input: Value =
        serde_json::from_str(include_str!("../../assets/cli/compose-example1.json")).unwrap();
    let to_f = |v: &Value| match v {
        Value::String(s) => {
            let (a, b) = s.split_once('/').unwrap();
            a.parse::<f64>().unwrap() / b.parse::<f64>().unwrap()
        }
        _ => v.as_f64().unwrap(),
    };
    let net: Vec<DVec3> = input["outer"]["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| DVec3::new(to_f(&p[0]), to_f(&p[1]), to_f(&p[2])))
        .collect();
    let surface = TensorNet::new(vec![2, 2], net).unwrap();
    for (k, uv) in [(0, [0.15, 0.2]), (4, [0.85, 0.7])] {
        let e = surface.eval(&uv).unwrap();
        let p = &pts[k];
        let got = DVec3::new(f(&p[0]), f(&p[1]), f(&p[2]));
        assert!((got - e).length() < 1e-14, "end point {k}: {got} vs {e}");
    }
}

#[test]
fn farin_example3_opposite_vertex() {
    let out = run(CliCommand::Join, "join-example3.json");
    let u0: Vec<f64> = out["u0"].as_array().unwrap().iter().map(f).collect();
    assert_eq!(u0, vec![-1.0, 3.0, -1.0]);
    // C¹ fixes the rows k = 0, 1 (4 + 3 ordinates); (n − r)(n − r + 1)/2 = 3 are free.
    assert_eq!(out["free"], 3);
    let det: Vec<bool> = out["determined"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b.as_bool().unwrap())
        .collect();
    assert_eq!(det.iter().filter(|&&b| b).count(), 7);
}

#[test]
fn clough_tocher_split_dimension_is_12() {
    let out = run(CliCommand::Dimension, "dimension-ct.json");
    assert_eq!(out["dimension"], 12);
}

#[test]
fn clough_tocher_c1_reproduces_the_cubic_source() {
    let out = run(CliCommand::CloughTocher, "clough-tocher-cubic.json");
    let cubic = |x: f64, y: f64| x * x * x - 2.0 * x * y * y + 0.5 * y + 1.0;
    let vals = out["values"].as_array().unwrap();
    for (k, (x, y)) in [(0.3, 0.3), (0.9, 0.9)].into_iter().enumerate() {
        assert!((f(&vals[k]) - cubic(x, y)).abs() < 1e-12, "query {k}");
    }
    assert!(vals[2].is_null(), "a query outside the hull gives null");
}

#[test]
fn bspline_composition_knot_multiplicity() {
    let out = run(CliCommand::Compose, "compose-bspline.json");
    // Quadratic curve (N = 2) in a biquadratic B-spline surface: degree N(l+m) = 8.
    let degree = out["result"]["degree"][0].as_u64().unwrap();
    assert_eq!(degree, 8);
    let bps = out["breakpoints"].as_array().unwrap();
    assert_eq!(bps.len(), 1, "the curve crosses the knot line u = 1/2 once");
    let e = bps[0]["continuity"].as_u64().unwrap();
    assert_eq!(e, 1, "C¹ across a simple knot of a quadratic spline");
    assert_eq!(bps[0]["multiplicity"].as_u64().unwrap(), degree - e);
}
