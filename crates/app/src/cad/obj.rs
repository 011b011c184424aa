//! Wavefront OBJ: the tessellated view. Each surface is an object (`o`) of vertices (`v`),
//! normals (`vn`) and triangles (`f v//vn`), tessellated by [`super::bspline::tessellate_surface`]
//! from the exact B-spline; each curve a polyline (`l`) through points of the exact curve.
//! Coordinates are the shortest round-trip decimals of the `f64` values.

use super::bspline::{sample_curve, tessellate_surface};
use super::{CadError, CadModel};
use std::fmt::Write;

/// Grid cells per knot span of a tessellated surface.
pub const SURFACE_CELLS: usize = 32;
/// Polyline segments per knot span of a curve.
pub const CURVE_SEGMENTS: usize = 200;

fn obj_name(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_ascii_graphic() { c } else { '_' })
        .collect()
}

/// The OBJ text of `model` ([`SURFACE_CELLS`], [`CURVE_SEGMENTS`]).
pub fn write(model: &CadModel) -> Result<String, CadError> {
    write_with(model, SURFACE_CELLS, CURVE_SEGMENTS)
}

/// The OBJ text of `model` with `cells` grid cells per knot span of a surface and `segments`
/// polyline segments per knot span of a curve.
pub fn write_with(model: &CadModel, cells: usize, segments: usize) -> Result<String, CadError> {
    let mut out = String::from("# Blossom: tessellated exact B-spline geometry\n");
    let mut base = 1usize;
    let bad = |what: &str, message: String| CadError::Compose {
        what: what.to_string(),
        message,
    };
    for s in &model.surfaces {
        let m = tessellate_surface(s, cells).map_err(|e| bad(&s.name, e))?;
        let _ = writeln!(out, "o {}", obj_name(&s.name));
        for p in &m.positions {
            let _ = writeln!(out, "v {} {} {}", p.x, p.y, p.z);
        }
        for n in &m.normals {
            let _ = writeln!(out, "vn {} {} {}", n.x, n.y, n.z);
        }
        for t in &m.triangles {
            let [a, b, c] = t.map(|i| i as usize + base);
            let _ = writeln!(out, "f {a}//{a} {b}//{b} {c}//{c}");
        }
        base += m.positions.len();
    }
    for c in &model.curves {
        let pts = sample_curve(c, segments).map_err(|e| bad(&c.name, e))?;
        let _ = writeln!(out, "o {}", obj_name(&c.name));
        for p in &pts {
            let _ = writeln!(out, "v {} {} {}", p.x, p.y, p.z);
        }
        out.push('l');
        for i in 0..pts.len() {
            let _ = write!(out, " {}", base + i);
        }
        out.push('\n');
        base += pts.len();
    }
    Ok(out)
}
