//! CAD export: the exported B-splines, evaluated by a de Boor written here (Cox–de Boor
//! recursion, independent of the writers and of `blossom`'s de Boor), equal the compositions
//! F(G(u, v)) and F(K(t)) evaluated pointwise; STEP and IGES read back bit for bit; golden
//! files for a small scene; the glTF container's structure; clear errors for bad inputs.

use blossom::glam::DVec3;
use blossom::tensor::TensorMap;
use blossom_app::cad::{self, CadCurve, CadError, CadModel, CadSurface, ExportOptions, Format};
use blossom_app::cli::export::{ExportArgs, run};
use blossom_app::document::Document;
use blossom_app::document::objects::tensor_object3;
use std::path::{Path, PathBuf};

fn asset(name: &str) -> Document {
    let p = format!("{}/../../assets/{name}", env!("CARGO_MANIFEST_DIR"));
    Document::load(Path::new(&p)).unwrap()
}

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/cad")
}

fn small() -> Document {
    Document::load(&golden_dir().join("small.json")).unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("blossom-cad-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// All N_{i,p}(t), i = 0..n, by the Cox–de Boor recursion run upwards from degree 0 (the
/// degree-0 function of the last nonempty span is closed at the domain's right end).
fn basis_all(knots: &[f64], p: usize, n: usize, t: f64) -> Vec<f64> {
    let m = knots.len();
    let end = knots[m - 1];
    let last = knots.iter().rposition(|&k| k < end).unwrap_or(0);
    let mut nb: Vec<f64> = (0..m - 1)
        .map(|i| {
            let (a, b) = (knots[i], knots[i + 1]);
            if (a <= t && t < b) || (t == end && i == last) {
                1.0
            } else {
                0.0
            }
        })
        .collect();
    for d in 1..=p {
        nb = (0..m - 1 - d)
            .map(|i| {
                let mut s = 0.0;
                let d1 = knots[i + d] - knots[i];
                if d1 > 0.0 {
                    s += (t - knots[i]) / d1 * nb[i];
                }
                let d2 = knots[i + d + 1] - knots[i + 1];
                if d2 > 0.0 {
                    s += (knots[i + d + 1] - t) / d2 * nb[i + 1];
                }
                s
            })
            .collect();
    }
    nb.truncate(n);
    nb
}

fn eval_surface(s: &CadSurface, u: f64, v: f64) -> DVec3 {
    let (nu, nv) = s.counts();
    let bu = basis_all(&s.knots[0], s.degree[0], nu, u);
    let bv = basis_all(&s.knots[1], s.degree[1], nv, v);
    let (mut p, mut w) = (DVec3::ZERO, 0.0);
    for i in 0..nu {
        for j in 0..nv {
            let wt = s.weights.as_ref().map_or(1.0, |w| w[i * nv + j]) * bu[i] * bv[j];
            p += s.points[i * nv + j] * wt;
            w += wt;
        }
    }
    p / w
}

fn eval_curve(c: &CadCurve, t: f64) -> DVec3 {
    let (mut p, mut w) = (DVec3::ZERO, 0.0);
    let b = basis_all(&c.knots, c.degree, c.points.len(), t);
    for (i, q) in c.points.iter().enumerate() {
        let wt = c.weights.as_ref().map_or(1.0, |w| w[i]) * b[i];
        p += *q * wt;
        w += wt;
    }
    p / w
}

/// A small deterministic generator of parameters in [0, 1].
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn read_step(m: &CadModel) -> CadModel {
    let text = cad::step::write(m, "t.step").unwrap();
    let r = cad::step::read(&text).unwrap();
    assert!(r.unsupported.is_empty(), "{:?}", r.unsupported);
    r.model
}

fn read_iges(m: &CadModel) -> CadModel {
    let text = cad::iges::write(m, "t.igs").unwrap();
    for (n, l) in text.lines().enumerate() {
        assert_eq!(l.len(), 80, "line {} has {} columns: {l:?}", n + 1, l.len());
    }
    let r = cad::iges::read(&text).unwrap();
    assert!(r.unsupported.is_empty(), "{:?}", r.unsupported);
    r.model
}

/// The same geometry, bit for bit (names aside: IGES writes labels).
fn same_bits(a: &CadModel, b: &CadModel, names: bool) {
    assert_eq!(a.surfaces.len(), b.surfaces.len());
    assert_eq!(a.curves.len(), b.curves.len());
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let pbits = |v: &[DVec3]| {
        v.iter()
            .flat_map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
            .collect::<Vec<_>>()
    };
    for (s, t) in a.surfaces.iter().zip(&b.surfaces) {
        assert_eq!(s.degree, t.degree);
        assert_eq!(bits(&s.knots[0]), bits(&t.knots[0]));
        assert_eq!(bits(&s.knots[1]), bits(&t.knots[1]));
        assert_eq!(pbits(&s.points), pbits(&t.points), "{}", s.name);
        assert_eq!(
            s.weights.as_deref().map(bits),
            t.weights.as_deref().map(bits)
        );
        if names {
            assert_eq!(s.name, t.name);
        }
    }
    for (c, d) in a.curves.iter().zip(&b.curves) {
        assert_eq!(c.degree, d.degree);
        assert_eq!(bits(&c.knots), bits(&d.knots));
        assert_eq!(pbits(&c.points), pbits(&d.points), "{}", c.name);
        assert_eq!(
            c.weights.as_deref().map(bits),
            d.weights.as_deref().map(bits)
        );
        if names {
            assert_eq!(c.name, d.name);
        }
    }
}

#[test]
fn vase_patches_read_back_from_step_and_iges_equal_lattice_of_embedded() {
    let doc = asset("ffd-vase.json");
    let model = CadModel::from_document(&doc).unwrap();
    assert_eq!(model.surfaces.len(), 8);
    let v = &doc.volumes[0];
    let lattice = tensor_object3("lattice", &v.lattice).unwrap();
    let scale = model.diagonal();
    let mut rng = Lcg(7);
    for back in [read_step(&model), read_iges(&model)] {
        same_bits(&model, &back, false);
        for (s, e) in back.surfaces.iter().zip(&v.embedded) {
            assert_eq!(s.degree, [18, 18], "Lasser Theorem 2: (2+2+2)·3");
            assert_eq!(s.counts(), (19, 19));
            let g: TensorMap<DVec3> = tensor_object3("embedded", e).unwrap();
            for _ in 0..20 {
                let (u, w) = (rng.next(), rng.next());
                let q = g.eval(&[u, w]).unwrap();
                let want = lattice.eval(&[q.x, q.y, q.z]).unwrap();
                let got = eval_surface(s, u, w);
                assert!((got - want).length() <= 1e-12 * scale, "{got} vs {want}");
            }
        }
    }
}

#[test]
fn rational_lattice_patches_are_rational_b_splines() {
    let mut doc = asset("ffd-vase.json");
    if let blossom_app::format::ObjectJson::Tensor(t) = &mut doc.volumes[0].lattice {
        t.weights = Some(
            (0..t.points.len())
                .map(|f| blossom_app::format::Num::Float(1.0 + 0.3 * (f as f64).cos().abs()))
                .collect(),
        );
    }
    let model = CadModel::from_document(&doc).unwrap();
    let v = &doc.volumes[0];
    let lattice = tensor_object3("lattice", &v.lattice).unwrap();
    let text = cad::step::write(&model, "r.step").unwrap();
    assert!(text.contains("RATIONAL_B_SPLINE_SURFACE("));
    let mut rng = Lcg(11);
    for back in [read_step(&model), read_iges(&model)] {
        same_bits(&model, &back, false);
        for (s, e) in back.surfaces.iter().zip(&v.embedded) {
            assert!(s.weights.is_some());
            let g = tensor_object3("embedded", e).unwrap();
            for _ in 0..10 {
                let (u, w) = (rng.next(), rng.next());
                let q = g.eval(&[u, w]).unwrap();
                let want = lattice.eval(&[q.x, q.y, q.z]).unwrap();
                assert!((eval_surface(s, u, w) - want).length() < 1e-12 * model.diagonal());
            }
        }
    }
}

/// Composed curves F(K(t)): Bézier on Bézier (default scene, degree 18), rational (Lasser's
/// Theorem 3 scene), B-spline surfaces with knot crossings (bspline-surface scene).
#[test]
fn composed_curves_equal_surface_of_curve() {
    for name in [
        "default.json",
        "lasser-theorem3-rational.json",
        "bspline-surface.json",
        "bspline-curve.json",
    ] {
        let doc = asset(name);
        let model = CadModel::from_document(&doc).unwrap();
        assert_eq!(model.curves.len(), doc.curves.len(), "{name}");
        let scale = model.diagonal();
        for back in [read_step(&model), read_iges(&model)] {
            same_bits(&model, &back, false);
            for (i, c) in back.curves.iter().enumerate() {
                let dc = &doc.curves[i];
                let kn = doc.curve_net(i).unwrap();
                let s = &model.surfaces[dc.surface];
                let (t0, t1) = c.domain();
                for k in 0..=16 {
                    let t = t0 + (t1 - t0) * k as f64 / 16.0;
                    // K(t) by the test's own de Boor on the domain curve (a Bézier curve is
                    // the B-spline on (0^{N+1}, 1^{N+1})), then F by the test's de Boor on the
                    // surface as written.
                    let (p, knots) = kn.spline.clone().unwrap_or_else(|| {
                        let n = kn.points.len() - 1;
                        (n, cad::bspline::bezier_knots(n))
                    });
                    let kc = CadCurve {
                        name: String::new(),
                        degree: p,
                        knots,
                        points: kn.points.iter().map(|q| q.extend(0.0)).collect(),
                        weights: kn.weights.clone(),
                    };
                    let uv = eval_curve(&kc, t);
                    let want = eval_surface(s, uv.x, uv.y);
                    let got = eval_curve(c, t);
                    assert!(
                        (got - want).length() <= 1e-11 * scale,
                        "{name} curve {i} t={t}: {got} vs {want}"
                    );
                }
            }
        }
    }
    // Lasser Theorem 1: degree (3+3)·3 = 18 for the default scene.
    let m = CadModel::from_document(&asset("default.json")).unwrap();
    assert_eq!(m.curves[0].degree, 18);
}

/// Compares the exported text with its golden file exactly (a line diff on a mismatch, the
/// new text written beside it); `UPDATE_SNAPSHOTS` writes a missing or differing golden and
/// fails naming it, as for the picture goldens.
fn golden(name: &str, got: &[u8]) {
    use blossom_render::SnapshotOutcome;
    let path = golden_dir().join(name);
    let text = std::str::from_utf8(got).unwrap_or_else(|e| panic!("{name}: {e}"));
    match blossom_render::check_text(text, &path) {
        Ok(SnapshotOutcome::Matched) => {}
        Ok(SnapshotOutcome::Updated { file, reason }) => {
            panic!("wrote {} ({reason}): look at it", file.display())
        }
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn golden_files_of_a_small_scene() {
    let model = CadModel::from_document(&small()).unwrap();
    assert_eq!(model.surfaces.len(), 2);
    assert_eq!(model.curves.len(), 2);
    // (1+2)·1 = 3, rational; (1+1)·1 = 2 with a knot where the line crosses u = 1/2.
    assert_eq!(model.curves[0].degree, 3);
    assert!(model.curves[0].weights.is_some());
    assert_eq!(model.curves[1].degree, 2);
    assert_eq!(
        model.curves[1].knots.len(),
        model.curves[1].points.len() + 3
    );
    golden(
        "small.step",
        cad::step::write(&model, "small.step").unwrap().as_bytes(),
    );
    golden(
        "small.igs",
        cad::iges::write(&model, "small.igs").unwrap().as_bytes(),
    );
    golden(
        "small.obj",
        cad::obj::write_with(&model, 2, 4).unwrap().as_bytes(),
    );
    let back = cad::step::read(&cad::step::write(&model, "small.step").unwrap()).unwrap();
    same_bits(&model, &back.model, true);
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(b[at..at + 4].try_into().unwrap())
}

#[test]
fn glb_structure() {
    let model = CadModel::from_document(&small()).unwrap();
    let glb = cad::gltf::write_with(&model, 2, 4).unwrap();
    assert_eq!(&glb[0..4], b"glTF");
    assert_eq!(u32_at(&glb, 4), 2);
    assert_eq!(u32_at(&glb, 8) as usize, glb.len());
    let jlen = u32_at(&glb, 12) as usize;
    assert_eq!(&glb[16..20], b"JSON");
    assert_eq!(jlen % 4, 0);
    let json: serde_json::Value = serde_json::from_slice(&glb[20..20 + jlen]).unwrap();
    let bin_at = 20 + jlen;
    let blen = u32_at(&glb, bin_at) as usize;
    assert_eq!(&glb[bin_at + 4..bin_at + 8], b"BIN\0");
    let bin = &glb[bin_at + 8..bin_at + 8 + blen];
    assert_eq!(bin_at + 8 + blen, glb.len());
    assert_eq!(json["asset"]["version"], "2.0");
    assert_eq!(
        json["buffers"][0]["byteLength"].as_u64().unwrap() as usize,
        blen
    );
    let meshes = json["meshes"].as_array().unwrap();
    assert_eq!(meshes.len(), 4);
    let acc = json["accessors"].as_array().unwrap();
    let views = json["bufferViews"].as_array().unwrap();
    let floats = |a: &serde_json::Value| -> Vec<f32> {
        let v = &views[a["bufferView"].as_u64().unwrap() as usize];
        let (off, len) = (
            v["byteOffset"].as_u64().unwrap() as usize,
            v["byteLength"].as_u64().unwrap() as usize,
        );
        assert_eq!(off % 4, 0);
        bin[off..off + len]
            .chunks(4)
            .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
            .collect()
    };
    // Surfaces: (2+1)² vertices per span grid, triangles; curves: line strips.
    for (k, m) in meshes.iter().enumerate() {
        let prim = &m["primitives"][0];
        let pos = &acc[prim["attributes"]["POSITION"].as_u64().unwrap() as usize];
        let values = floats(pos);
        let count = pos["count"].as_u64().unwrap() as usize;
        assert_eq!(values.len(), 3 * count);
        for d in 0..3 {
            let lo = values
                .iter()
                .skip(d)
                .step_by(3)
                .copied()
                .fold(f32::INFINITY, f32::min);
            let hi = values
                .iter()
                .skip(d)
                .step_by(3)
                .copied()
                .fold(f32::NEG_INFINITY, f32::max);
            assert_eq!(pos["min"][d].as_f64().unwrap() as f32, lo);
            assert_eq!(pos["max"][d].as_f64().unwrap() as f32, hi);
        }
        if k < 2 {
            assert_eq!(prim["mode"], 4);
            let spans_u = if k == 0 { 1 } else { 2 };
            assert_eq!(count, (2 * spans_u + 1) * 3);
            let idx = &acc[prim["indices"].as_u64().unwrap() as usize];
            assert_eq!(idx["count"].as_u64().unwrap() as usize, 6 * 2 * spans_u * 2);
            let nrm = floats(&acc[prim["attributes"]["NORMAL"].as_u64().unwrap() as usize]);
            for n in nrm.chunks(3) {
                let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                assert!((len - 1.0).abs() < 1e-5);
            }
            // The first vertex is the surface's corner S(u0, v0) = its first control point.
            let p0 = model.surfaces[k].points[0];
            assert_eq!(&values[0..3], &[p0.x as f32, p0.y as f32, p0.z as f32]);
        } else {
            assert_eq!(prim["mode"], 3, "LINE_STRIP");
            let c = &model.curves[k - 2];
            let spans = if k == 2 { 1 } else { 2 };
            assert_eq!(count, 4 * spans + 1);
            let (t0, t1) = c.domain();
            for (i, p) in values.chunks(3).enumerate() {
                let t = t0 + (t1 - t0) * i as f64 / (count - 1) as f64;
                let q = eval_curve(c, t);
                assert!((DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64) - q).length() < 1e-6);
            }
        }
    }
}

#[test]
fn tessellation_points_lie_on_the_exact_surfaces() {
    let model = CadModel::from_document(&asset("ffd-vase.json")).unwrap();
    for s in &model.surfaces {
        let m = cad::bspline::tessellate_surface(s, 4).unwrap();
        let [(u0, u1), (v0, v1)] = s.domain();
        for (k, p) in m.positions.iter().enumerate() {
            let (i, j) = (k / 5, k % 5);
            let q = eval_surface(
                s,
                u0 + (u1 - u0) * i as f64 / 4.0,
                v0 + (v1 - v0) * j as f64 / 4.0,
            );
            assert!((*p - q).length() < 1e-12 * model.diagonal());
        }
        // Normals: unit, and orthogonal to the grid's tangents (a finite-difference check).
        for (k, n) in m.normals.iter().enumerate() {
            assert!((n.length() - 1.0).abs() < 1e-12);
            let (i, j) = (k / 5, k % 5);
            let [(u0, u1), (v0, v1)] = s.domain();
            let (u, v) = (
                u0 + (u1 - u0) * i as f64 / 4.0,
                v0 + (v1 - v0) * j as f64 / 4.0,
            );
            let h = 1e-6;
            let du = eval_surface(s, (u + h).min(u1), v) - eval_surface(s, (u - h).max(u0), v);
            let dv = eval_surface(s, u, (v + h).min(v1)) - eval_surface(s, u, (v - h).max(v0));
            if du.length() > 1e-9 && dv.length() > 1e-9 {
                assert!(n.dot(du.normalize()).abs() < 1e-4, "{n} · {du}");
                assert!(n.dot(dv.normalize()).abs() < 1e-4);
            }
        }
    }
}

fn args(scene: &Path, out: &Path) -> ExportArgs {
    ExportArgs {
        scene: scene.to_path_buf(),
        output: out.to_path_buf(),
        max_degree: None,
        tolerance: 1e-9,
    }
}

#[test]
fn the_subcommand_writes_every_format() {
    let scene = golden_dir().join("small.json");
    let text = std::fs::read_to_string(&scene).unwrap();
    for ext in ["step", "stp", "igs", "iges", "glb", "obj"] {
        let out = tmp(&format!("small.{ext}"));
        let v = run(&text, &args(&scene, &out)).unwrap();
        assert_eq!(v["surfaces"], 2);
        assert_eq!(v["curves"], 2);
        let bytes = std::fs::read(&out).unwrap();
        assert_eq!(v["bytes"].as_u64().unwrap() as usize, bytes.len());
        let f = Format::from_path(&out).unwrap();
        assert_eq!(v["format"], f.name());
    }
    let step = std::fs::read_to_string(tmp("small.step")).unwrap();
    assert!(step.starts_with("ISO-10303-21;"));
    let obj = std::fs::read_to_string(tmp("small.obj")).unwrap();
    assert!(obj.lines().any(|l| l.starts_with("l ")));
    assert!(obj.lines().any(|l| l.starts_with("vn ")));
}

#[test]
fn bad_inputs_give_clear_errors() {
    let scene = golden_dir().join("small.json");
    let text = std::fs::read_to_string(&scene).unwrap();
    let e = run(&text, &args(&scene, &tmp("out.stl")))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("out.stl") && e.contains(".step") && e.contains(".igs"),
        "{e}"
    );
    let e = run(
        &text,
        &args(&scene, Path::new("/nonexistent-dir/x/out.step")),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("cannot write") && e.contains("/nonexistent-dir/x/out.step"),
        "{e}"
    );
    let e = run(
        r#"{"version": 1, "title": "empty"}"#,
        &args(&scene, &tmp("e.step")),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("nothing to export"), "{e}");
    // Only a Bézier triangle: nothing exportable, and the message says what was left out.
    let tri = std::fs::read_to_string(format!(
        "{}/../../assets/farin-fig3-triangle.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let e = run(&tri, &args(&scene, &tmp("t.igs")))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("nothing to export") && e.contains("triangle"),
        "{e}"
    );
    let e = run("{", &args(&scene, &tmp("x.step")))
        .unwrap_err()
        .to_string();
    assert!(!e.is_empty());
    let mut a = args(&scene, &tmp("x.step"));
    a.tolerance = -1.0;
    let e = run(&text, &a).unwrap_err().to_string();
    assert!(e.contains("--tolerance"), "{e}");
    a.tolerance = 1e-9;
    a.max_degree = Some(0);
    let e = run(&text, &a).unwrap_err().to_string();
    assert!(e.contains("--max-degree"), "{e}");
    // A triangle next to a tensor surface: exported, with a note.
    let mut doc = small();
    let t = Document::from_json(&tri).unwrap();
    doc.surfaces.push(t.surfaces[0].clone());
    let s = cad::export_document(&doc, &tmp("withtri.step"), &ExportOptions::default()).unwrap();
    assert_eq!(s.surfaces, 2);
    assert!(
        s.notes.iter().any(|n| n.contains("triangle")),
        "{:?}",
        s.notes
    );
}

#[test]
fn readers_name_what_they_cannot_read() {
    let e = cad::step::read("ISO-10303-21;\nHEADER;\nENDSEC;\nDATA;\n#1=CARTESIAN_POINT('',(0.,0.,0.));\n#2=B_SPLINE_CURVE_WITH_KNOTS('',2,(#1,#1),.UNSPECIFIED.,.F.,.F.,(2,2),(0.,1.),.UNSPECIFIED.);\nENDSEC;\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("#2") && e.contains("line 6"), "{e}");
    let r = cad::step::read("DATA;\n#5=PLANE('',#6);\n#7=CARTESIAN_POINT('',(1.,2.));\nENDSEC;\n")
        .unwrap();
    assert_eq!(r.unsupported, vec!["PLANE #5 (line 2)".to_string()]);
    let e = cad::step::read("DATA;\n#1=FOO('unterminated);\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("STEP line 2"), "{e}");
    assert!(matches!(
        cad::step::read("nothing"),
        Err(CadError::Parse { .. })
    ));
    let e = cad::iges::read("short line\n").unwrap_err().to_string();
    assert!(e.contains("line 1"), "{e}");
    // A line (entity 110) in an otherwise valid file is named.
    let model = CadModel::from_document(&small()).unwrap();
    let text = cad::iges::write(&model, "a.igs").unwrap();
    let text = text.replacen("     128", "     110", 1);
    let r = cad::iges::read(&text).unwrap();
    assert_eq!(r.unsupported.len(), 1);
    assert!(
        r.unsupported[0].contains("type 110") && r.unsupported[0].contains("directory entry 1")
    );
}

/// The max distance, over a grid of n × n parameters, between a written surface (this file's
/// de Boor) and F(G(u, v)) of the volume's lattice F and embedded patch G (de Casteljau).
fn ffd_distance(doc: &Document, k: usize, s: &CadSurface, n: usize) -> f64 {
    let v = &doc.volumes[0];
    let lattice = tensor_object3("lattice", &v.lattice).unwrap();
    let g = tensor_object3("embedded", &v.embedded[k]).unwrap();
    let mut d: f64 = 0.0;
    for i in 0..=n {
        for j in 0..=n {
            let (u, w) = (i as f64 / n as f64, j as f64 / n as f64);
            let q = g.eval(&[u, w]).unwrap();
            let want = lattice.eval(&[q.x, q.y, q.z]).unwrap();
            d = d.max((eval_surface(s, u, w) - want).length());
        }
    }
    d
}

#[test]
fn a_degree_limit_approximates_within_the_tolerance() {
    let doc = asset("ffd-vase.json");
    let exact = CadModel::from_document(&doc).unwrap();
    let diag = exact.diagonal();
    for (k, rel) in [(8, 1e-9), (5, 1e-9), (3, 1e-6)] {
        let mut m = exact.clone();
        let tol = rel * diag;
        let rep = cad::approx::limit_degree(&mut m, k, tol).unwrap();
        assert_eq!(rep.len(), 8);
        for (i, (s, r)) in m.surfaces.iter().zip(&rep).enumerate() {
            assert!(s.degree[0] <= k && s.degree[1] <= k);
            assert_eq!(r.from, [18, 18]);
            assert!(r.error <= tol, "{}", r.error);
            // Measured here independently, on another grid: within the tolerance too (the
            // reported bound is a sample maximum, so allow a small factor).
            let d = ffd_distance(&doc, i, s, 37);
            assert!(d <= 1.5 * tol, "degree {k}, patch {i}: {d:e} > {tol:e}");
            assert!(
                d <= 1.5 * r.error + 1e-14 * diag,
                "reported {:e}, measured {d:e}",
                r.error
            );
        }
        // Through STEP and back, still bit for bit.
        same_bits(&m, &read_step(&m), true);
    }
    // Too low a degree for the tolerance: an error naming the patch and the error reached.
    let mut m = exact.clone();
    let e = cad::approx::limit_degree(&mut m, 2, 1e-9 * diag).unwrap_err();
    match &e {
        CadError::Tolerance { patch, reached, .. } => {
            assert!(patch.starts_with("volumes[0].embedded[0]"), "{patch}");
            assert!(*reached > 1e-9 * diag && reached.is_finite());
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("volumes[0].embedded[0]"), "{e}");
}

#[test]
fn the_teapot_fits_opencascades_degree_limit() {
    let doc = asset("ffd-teapot.json");
    let scene = PathBuf::from("teapot.json");
    let text = serde_json::to_string(&doc).unwrap();
    let out = tmp("teapot.step");
    let mut a = args(&scene, &out);
    a.max_degree = Some(25);
    let v = run(&text, &a).unwrap();
    assert_eq!(v["surfaces"], 32);
    assert_eq!(v["max_degree"], 25);
    let model = cad::step::read(&std::fs::read_to_string(&out).unwrap())
        .unwrap()
        .model;
    let diag = CadModel::from_document(&doc).unwrap().diagonal();
    for (i, s) in model.surfaces.iter().enumerate() {
        assert_eq!(s.degree, [25, 25], "exact: (3+3+3)·3 = 27");
        assert!(ffd_distance(&doc, i, s, 9) <= 1e-9 * diag);
    }
    assert!(v["max_error"].as_f64().unwrap() <= 1e-9 * diag);
    assert_eq!(v["notes"].as_array().unwrap().len(), 32);
}

#[test]
fn curves_above_the_limit_are_approximated_too() {
    let doc = asset("default.json");
    let exact = CadModel::from_document(&doc).unwrap();
    let mut m = exact.clone();
    let tol = 1e-9 * m.diagonal();
    let rep = cad::approx::limit_degree(&mut m, 10, tol).unwrap();
    assert_eq!(rep.len(), 1, "the bicubic surface stays exact");
    assert!(rep[0].curve && rep[0].from[0] == 18 && rep[0].to[0] == 10);
    assert_eq!(m.surfaces, exact.surfaces);
    let (c, e) = (&m.curves[0], &exact.curves[0]);
    for k in 0..=200 {
        let t = k as f64 / 200.0;
        assert!((eval_curve(c, t) - eval_curve(e, t)).length() <= 1.5 * tol);
    }
}

#[test]
fn import_reads_step_iges_and_bpt_into_a_scene() {
    use blossom_app::cad::import::{import_file, read_bpt};
    let model = CadModel::from_document(&small()).unwrap();
    for name in ["back.step", "back.igs"] {
        let path = tmp(name);
        std::fs::write(
            &path,
            cad::encode(&model, Format::from_path(&path).unwrap(), name).unwrap(),
        )
        .unwrap();
        let im = import_file(&path).unwrap();
        assert_eq!(im.document.surfaces.len(), 2);
        assert!(
            im.notes[0].contains("2 curve(s) not imported"),
            "{:?}",
            im.notes
        );
        // The scene's surfaces are the written ones, bit for bit, and export the same again.
        let again = CadModel::from_document(&im.document).unwrap();
        let mut want = model.clone();
        want.curves.clear();
        same_bits(&want, &again, false);
    }
    // Unsupported entities are named.
    let step = "ISO-10303-21;\nDATA;\n#1=CYLINDRICAL_SURFACE('',#2,1.);\nENDSEC;\n";
    let path = tmp("cyl.step");
    std::fs::write(&path, step).unwrap();
    let e = import_file(&path).unwrap_err().to_string();
    assert!(e.contains("CYLINDRICAL_SURFACE #1 (line 3)"), "{e}");
    // Newell's format: one bilinear and one biquadratic patch.
    let bpt = "2\n1 1\n0 0 0\n0 1 0\n1 0 0\n1 1 1\n2 2\n0 0 0\n0 1 0\n0 2 0\n1 0 0\n1 1 1\n1 2 0\n2 0 0\n2 1 0\n2 2 .5\n";
    let im = read_bpt(bpt, "two").unwrap();
    assert_eq!(im.document.surfaces.len(), 2);
    let net = im.document.surface_net(1).unwrap();
    assert_eq!(net.degree, (2, 2));
    assert_eq!(net.points[4], DVec3::new(1.0, 1.0, 1.0));
    assert_eq!(net.points[8], DVec3::new(2.0, 2.0, 0.5));
    let e = read_bpt("1\n1 1\n0 0 0\n0 1\n", "bad")
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 4") && e.contains("patch 0"), "{e}");
    let e = read_bpt("1\n1 1\n0 0 0\n0 1 0\n1 0 0\n", "short")
        .unwrap_err()
        .to_string();
    assert!(e.contains("ends inside"), "{e}");
    let e = import_file(Path::new("x.dxf")).unwrap_err().to_string();
    assert!(e.contains("x.dxf") && e.contains(".bpt"), "{e}");
    let e = import_file(&tmp("missing.step")).unwrap_err().to_string();
    assert!(
        e.contains("cannot read") && e.contains("missing.step"),
        "{e}"
    );
}

#[test]
fn odd_geometry_exports_without_panics() {
    // A degree-0 direction, a collapsed edge (all of one row at one point), huge coordinates.
    let scene = r#"{"version": 1, "surfaces": [
        {"object": {"type": "tensor", "degree": [0, 2], "points": [[0,0,0],[1,1,0],[2,0,1]]}},
        {"object": {"type": "tensor", "degree": [1, 1], "points": [[0,0,0],[0,0,0],[1,0,0],[1,1,0]]}},
        {"object": {"type": "tensor", "degree": [1, 1], "points": [[1e300,0,0],[0,1e300,0],[0,0,1e300],[-1e300,-1e300,0]]}}],
      "curves": [{"surface": 1, "object": {"type": "tensor", "degree": [2], "points": [[0,0],[0.5,1],[1,0.5]]}}]}"#;
    let doc = Document::from_json(scene).unwrap();
    for ext in ["step", "igs", "glb", "obj"] {
        let out = tmp(&format!("odd.{ext}"));
        let r = cad::export_document(&doc, &out, &ExportOptions::default());
        match r {
            Ok(s) => assert_eq!(s.surfaces, 3, "{ext}"),
            // glTF stores f32: 1e300 does not fit, and the message says which surface.
            Err(e) => {
                assert_eq!(ext, "glb", "{e}");
                assert!(e.to_string().contains("surfaces[2]"), "{e}");
            }
        }
    }
    let m = CadModel::from_document(&doc).unwrap();
    same_bits(&m, &read_step(&m), true);
    same_bits(&m, &read_iges(&m), false);
    // With a degree limit too.
    let opts = ExportOptions {
        max_degree: Some(1),
        tolerance: 1e-9,
    };
    let r = cad::export_document(&doc, &tmp("odd1.step"), &opts);
    assert!(r.is_ok() || r.unwrap_err().to_string().contains("curves[0]"));
}
