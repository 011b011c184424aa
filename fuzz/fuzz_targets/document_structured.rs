//! The document loader on structured inputs: libFuzzer's bytes are read (with `arbitrary`) as
//! a scene in the shape of docs/FORMATS.md §5 — surfaces, curves, volumes and triangulations
//! with degrees, counts, numbers (doubles, exact strings, bad spellings), weights, knots,
//! indices and view fields — written as JSON and loaded. Counts are right or off by a few,
//! numbers are mostly sensible, so the inputs get past the JSON syntax and the shape checks
//! into validation, where the byte-level `document` target rarely arrives. The checks are
//! those of `document`: a one-line error, or a document that saves and loads back to itself.
#![no_main]

use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;
use serde_json::{Value, json};

/// A number as a scene may spell it (docs/FORMATS.md §1).
#[derive(Debug, Arbitrary)]
enum Num {
    /// A small double: k/8 for k in −64…64.
    Small(i8),
    /// Any double (NaN and infinities are written as strings, the only way JSON can).
    Double(f64),
    /// An exact fraction p/q.
    Fraction(i16, u8),
    /// An exact decimal with an exponent, "m e k".
    Decimal(i32, i16),
    /// A string that is not a number, or a refused spelling.
    Bad(BadNum),
}

#[derive(Debug, Arbitrary)]
enum BadNum {
    Nan,
    Inf,
    DivZero,
    Word,
    HugeExponent,
}

impl Num {
    fn json(&self) -> Value {
        match *self {
            Num::Small(k) => json!(f64::from(k) / 8.0),
            Num::Double(x) if x.is_finite() => json!(x),
            Num::Double(x) => json!(x.to_string()),
            Num::Fraction(p, q) => json!(format!("{p}/{q}")),
            Num::Decimal(m, e) => json!(format!("{m}e{}", e % 500)),
            Num::Bad(BadNum::Nan) => json!("NaN"),
            Num::Bad(BadNum::Inf) => json!("-inf"),
            Num::Bad(BadNum::DivZero) => json!("1/0"),
            Num::Bad(BadNum::Word) => json!("abc"),
            Num::Bad(BadNum::HugeExponent) => json!("1e999"),
        }
    }
}

/// A count as the format wants it, or off by `off` (mostly 0).
#[derive(Debug, Arbitrary)]
struct Off(i8);

impl Off {
    fn apply(&self, n: usize) -> usize {
        // Three in four inputs keep the right count.
        if self.0 & 3 != 0 {
            n
        } else {
            n.saturating_add_signed(isize::from(self.0 >> 4))
        }
    }
}

fn nums(src: &[Num], n: usize) -> Vec<Value> {
    (0..n)
        .map(|i| src.get(i % src.len().max(1)).map_or(json!(0.5), Num::json))
        .collect()
}

fn points(src: &[Num], n: usize, dim: usize) -> Value {
    let flat = nums(src, n * dim);
    Value::Array(flat.chunks(dim.max(1)).map(|c| json!(c)).collect())
}

/// A tensor-product or B-spline object with `params` parameters and `dim` coordinates.
#[derive(Debug, Arbitrary)]
struct Object {
    bspline: bool,
    degree: Vec<u8>,
    pieces: Vec<u8>,
    off: Off,
    coords: Vec<Num>,
    weights: Option<Vec<Num>>,
    knots: Vec<Num>,
    sorted_knots: bool,
}

impl Object {
    fn json(&self, params: usize, dim: usize) -> Value {
        let degree: Vec<usize> = (0..params)
            .map(|d| usize::from(self.degree.get(d).copied().unwrap_or(2) % 7))
            .collect();
        let mut count = 1usize;
        let mut knots = Vec::new();
        for (d, &p) in degree.iter().enumerate() {
            if self.bspline {
                let m = p + 1 + usize::from(self.pieces.get(d).copied().unwrap_or(0) % 4);
                let inner = m - p - 1;
                let mut kv: Vec<Value> = vec![json!(0); p + 1];
                for i in 0..inner {
                    kv.push(if self.sorted_knots {
                        json!(format!("{}/{}", i + 1, inner + 1))
                    } else {
                        self.knots.get(i).map_or(json!(0.5), Num::json)
                    });
                }
                kv.extend(vec![json!(1); p + 1]);
                knots.push(Value::Array(kv));
                count *= m;
            } else {
                count *= p + 1;
            }
        }
        let count = self.off.apply(count).min(4096);
        let mut o = json!({
            "type": if self.bspline { "bspline" } else { "tensor" },
            "degree": degree,
            "points": points(&self.coords, count, dim),
        });
        if self.bspline {
            o["knots"] = json!(knots);
        }
        if let Some(w) = &self.weights {
            o["weights"] = json!(nums(w, count));
        }
        o
    }
}

/// A triangle patch (docs/FORMATS.md §4): degree n, (n+1)(n+2)/2 ordinates.
#[derive(Debug, Arbitrary)]
struct TrianglePatch {
    degree: u8,
    off: Off,
    functional: bool,
    coords: Vec<Num>,
    domain: Option<[[i8; 2]; 3]>,
}

impl TrianglePatch {
    fn json(&self) -> Value {
        let n = usize::from(self.degree % 7);
        let count = self.off.apply((n + 1) * (n + 2) / 2);
        let mut o = json!({
            "type": "triangle",
            "degree": n,
            "points": if self.functional {
                Value::Array(nums(&self.coords, count))
            } else {
                points(&self.coords, count, 3)
            },
        });
        if let Some(d) = self.domain {
            o["domain"] = json!(d);
        }
        o
    }
}

#[derive(Debug, Arbitrary)]
enum Surface {
    Net(Object, bool),
    Triangle(TrianglePatch),
}

#[derive(Debug, Arbitrary)]
struct Curve {
    surface: Option<u8>,
    object: Object,
    color: Option<[i16; 3]>,
}

#[derive(Debug, Arbitrary)]
struct Volume {
    lattice: Object,
    embedded: Vec<Object>,
}

#[derive(Debug, Arbitrary)]
struct CloughTocher {
    c2: bool,
    edge: u8,
    franke: bool,
    split: Option<u8>,
    step: Option<u8>,
    gradients: Option<Vec<Num>>,
}

#[derive(Debug, Arbitrary)]
struct Triangulation {
    /// Vertices on a 1/16 grid, so that collinear and repeated points are common.
    points: Vec<(u8, u8)>,
    exact: bool,
    triangles: Vec<[u8; 3]>,
    values: Option<Vec<Num>>,
    degree: Option<u8>,
    smoothness: Option<u8>,
    ordinates: Option<(Off, Vec<Num>)>,
    clough_tocher: Option<CloughTocher>,
    curves: Vec<Object>,
    join: Option<[u8; 2]>,
}

impl Triangulation {
    fn json(&self) -> Value {
        let pts: Vec<Value> = self
            .points
            .iter()
            .take(40)
            .map(|&(x, y)| {
                let (x, y) = (x % 17, y % 17);
                if self.exact {
                    json!([format!("{x}/16"), format!("{y}/16")])
                } else {
                    json!([f64::from(x) / 16.0, f64::from(y) / 16.0])
                }
            })
            .collect();
        let np = pts.len();
        let modp = |i: u8| usize::from(i) % (np + 1);
        let tris: Vec<Value> = self
            .triangles
            .iter()
            .take(60)
            .map(|t| json!([modp(t[0]), modp(t[1]), modp(t[2])]))
            .collect();
        let mut o = json!({ "points": pts, "triangles": tris });
        if let Some(v) = &self.values {
            o["values"] = json!(nums(v, np));
        }
        if let Some(d) = self.degree {
            let n = usize::from(d % 9);
            o["degree"] = json!(n);
            if let Some((off, ords)) = &self.ordinates {
                let per = off.apply((n + 1) * (n + 2) / 2);
                let rows: Vec<Value> = (0..tris.len())
                    .map(|_| Value::Array(nums(ords, per)))
                    .collect();
                o["ordinates"] = json!(rows);
            }
        }
        if let Some(r) = self.smoothness {
            o["smoothness"] = json!(r % 9);
        }
        if let Some(ct) = &self.clough_tocher {
            let mut c = json!({
                "scheme": if ct.c2 { "c2" } else { "c1" },
                "edge": (["data", "normal-linear", "centroid-linear", "other"][usize::from(ct.edge % 4)]),
            });
            if ct.franke {
                c["source"] = json!("franke");
            }
            if let Some(s) = ct.split {
                c["split"] = json!(s);
            }
            if let Some(s) = ct.step {
                c["step"] = json!(s % 8);
            }
            if let Some(g) = &ct.gradients {
                c["gradients"] = points(g, np, 2);
            }
            o["clough_tocher"] = c;
        }
        if !self.curves.is_empty() {
            let cs: Vec<Value> = self
                .curves
                .iter()
                .take(3)
                .map(|c| json!({ "object": c.json(1, 2) }))
                .collect();
            o["curves"] = json!(cs);
        }
        if let Some(j) = self.join {
            o["display"] = json!({ "join": j, "shading": "zebra" });
        }
        o
    }
}

#[derive(Debug, Arbitrary)]
struct View {
    workspace: u8,
    theme: bool,
    shading: u8,
    camera: Option<[Num; 3]>,
    teaching: Option<(u8, u16, Num)>,
}

impl View {
    fn json(&self) -> Value {
        let mut v = json!({
            "workspace": (["composition", "ffd", "triangles", "none"][usize::from(self.workspace % 4)]),
            "theme": if self.theme { "light" } else { "dark" },
            "shading": (["lambert", "zebra", "isophote"][usize::from(self.shading % 3)]),
        });
        if let Some([yaw, pitch, d]) = &self.camera {
            v["camera"] = json!({"yaw": yaw.json(), "pitch": pitch.json(), "distance": d.json()});
        }
        if let Some((stage, combination, t)) = &self.teaching {
            v["teaching"] = json!({"stage": stage, "combination": combination, "t": t.json()});
        }
        v
    }
}

#[derive(Debug, Arbitrary)]
struct Doc {
    surfaces: Vec<Surface>,
    curves: Vec<Curve>,
    volumes: Vec<Volume>,
    triangulations: Vec<Triangulation>,
    view: Option<View>,
}

impl Doc {
    fn json(&self) -> Value {
        let surfaces: Vec<Value> = self
            .surfaces
            .iter()
            .take(3)
            .map(|s| match s {
                Surface::Net(o, planar) => {
                    json!({"object": o.json(2, if *planar { 2 } else { 3 })})
                }
                Surface::Triangle(t) => json!({"object": t.json()}),
            })
            .collect();
        let curves: Vec<Value> = self
            .curves
            .iter()
            .take(4)
            .map(|c| {
                let mut v = json!({"object": c.object.json(1, 2)});
                if let Some(s) = c.surface {
                    v["surface"] = json!(s % 4);
                }
                if let Some(col) = c.color {
                    v["color"] = json!(col);
                }
                v
            })
            .collect();
        let volumes: Vec<Value> = self
            .volumes
            .iter()
            .take(2)
            .map(|v| {
                let emb: Vec<Value> = v.embedded.iter().take(2).map(|o| o.json(2, 3)).collect();
                json!({"lattice": v.lattice.json(3, 3), "embedded": emb})
            })
            .collect();
        let tris: Vec<Value> = self
            .triangulations
            .iter()
            .take(2)
            .map(Triangulation::json)
            .collect();
        let mut d = json!({
            "version": 1,
            "title": "fuzz",
            "surfaces": surfaces,
            "curves": curves,
            "volumes": volumes,
            "triangulations": tris,
        });
        if let Some(v) = &self.view {
            d["view"] = v.json();
        }
        d
    }
}

fuzz_target!(|doc: Doc| blossom_fuzz::check_document(&doc.json().to_string()));
