//! glTF 2.0 binary (`.glb`): the tessellated view, written by hand (the container is a
//! 12-byte header, a JSON chunk and a BIN chunk, glTF 2.0 §4.4; the JSON through
//! `serde_json`).
//!
//! Each surface is a mesh of one `TRIANGLES` primitive (mode 4) with `POSITION` and `NORMAL`
//! (`FLOAT` VEC3, positions with `min`/`max`) and `UNSIGNED_INT` indices, tessellated from the
//! exact B-spline ([`super::bspline::tessellate_surface`]); each curve a mesh of one
//! `LINE_STRIP` primitive (mode 3) through points of the exact curve. Vertex data is `f32`, as
//! glTF requires. The scene's z-up coordinates are kept in the buffers; a root node rotates
//! them into glTF's y-up frame.

use super::bspline::{TriMesh, sample_curve, tessellate_surface};
use super::obj::{CURVE_SEGMENTS, SURFACE_CELLS};
use super::{CadError, CadModel};
use blossom::glam::DVec3;
use serde_json::{Value, json};

const FLOAT: u32 = 5126;
const UNSIGNED_INT: u32 = 5125;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Builder {
    fn view(&mut self, bytes: &[u8], target: u32) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        self.views.push(json!({
            "buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len(), "target": target
        }));
        self.bin.extend_from_slice(bytes);
        self.views.len() - 1
    }

    fn vec3(&mut self, v: &[DVec3], with_bounds: bool) -> usize {
        let f: Vec<[f32; 3]> = v
            .iter()
            .map(|p| [p.x as f32, p.y as f32, p.z as f32])
            .collect();
        let bytes: Vec<u8> = f.iter().flatten().flat_map(|x| x.to_le_bytes()).collect();
        let view = self.view(&bytes, ARRAY_BUFFER);
        let mut acc = json!({
            "bufferView": view, "componentType": FLOAT, "count": v.len(), "type": "VEC3"
        });
        if with_bounds {
            let mut lo = [f32::INFINITY; 3];
            let mut hi = [f32::NEG_INFINITY; 3];
            for p in &f {
                for k in 0..3 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
            acc["min"] = json!(lo);
            acc["max"] = json!(hi);
        }
        self.accessors.push(acc);
        self.accessors.len() - 1
    }

    fn indices(&mut self, m: &TriMesh) -> usize {
        let bytes: Vec<u8> = m
            .triangles
            .iter()
            .flatten()
            .flat_map(|i| i.to_le_bytes())
            .collect();
        let view = self.view(&bytes, ELEMENT_ARRAY_BUFFER);
        let max = m.triangles.iter().flatten().max().copied().unwrap_or(0);
        self.accessors.push(json!({
            "bufferView": view, "componentType": UNSIGNED_INT, "count": 3 * m.triangles.len(),
            "type": "SCALAR", "min": [0], "max": [max]
        }));
        self.accessors.len() - 1
    }
}

/// The `.glb` bytes of `model` ([`SURFACE_CELLS`], [`CURVE_SEGMENTS`]).
pub fn write(model: &CadModel) -> Result<Vec<u8>, CadError> {
    write_with(model, SURFACE_CELLS, CURVE_SEGMENTS)
}

fn finite(what: &str, pts: &[DVec3]) -> Result<(), CadError> {
    if pts.iter().all(|p| p.as_vec3().is_finite()) {
        Ok(())
    } else {
        Err(CadError::Compose {
            what: what.to_string(),
            message: "a point does not fit in 32-bit floats".into(),
        })
    }
}

/// The `.glb` bytes of `model` with `cells` grid cells per knot span of a surface and
/// `segments` line-strip segments per knot span of a curve.
pub fn write_with(model: &CadModel, cells: usize, segments: usize) -> Result<Vec<u8>, CadError> {
    let bad = |what: &str, message: String| CadError::Compose {
        what: what.to_string(),
        message,
    };
    let mut b = Builder::default();
    let mut meshes = Vec::new();
    for s in &model.surfaces {
        let m = tessellate_surface(s, cells).map_err(|e| bad(&s.name, e))?;
        finite(&s.name, &m.positions)?;
        let pos = b.vec3(&m.positions, true);
        let nrm = b.vec3(&m.normals, false);
        let idx = b.indices(&m);
        meshes.push(json!({"name": s.name, "primitives": [{
            "attributes": {"POSITION": pos, "NORMAL": nrm}, "indices": idx, "mode": 4,
            "material": 0
        }]}));
    }
    for c in &model.curves {
        let pts = sample_curve(c, segments).map_err(|e| bad(&c.name, e))?;
        finite(&c.name, &pts)?;
        let pos = b.vec3(&pts, true);
        meshes.push(json!({"name": c.name, "primitives": [{
            "attributes": {"POSITION": pos}, "mode": 3, "material": 1
        }]}));
    }
    while !b.bin.len().is_multiple_of(4) {
        b.bin.push(0);
    }
    let n = meshes.len();
    let mut nodes: Vec<Value> = (0..n).map(|i| json!({"mesh": i})).collect();
    let h = std::f64::consts::FRAC_1_SQRT_2;
    nodes.push(json!({
        "name": "z-up", "rotation": [-h, 0.0, 0.0, h], "children": (0..n).collect::<Vec<_>>()
    }));
    let doc = json!({
        "asset": {"version": "2.0", "generator": "Blossom"},
        "scene": 0,
        "scenes": [{"nodes": [n]}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": [
            {"name": "surface", "doubleSided": true,
             "pbrMetallicRoughness": {"baseColorFactor": [0.75, 0.78, 0.85, 1.0],
                                      "metallicFactor": 0.0, "roughnessFactor": 0.6}},
            {"name": "curve",
             "pbrMetallicRoughness": {"baseColorFactor": [0.86, 0.31, 0.47, 1.0],
                                      "metallicFactor": 0.0, "roughnessFactor": 1.0}}
        ],
        "accessors": b.accessors,
        "bufferViews": b.views,
        "buffers": [{"byteLength": b.bin.len()}],
    });
    let mut json = serde_json::to_vec(&doc).map_err(|e| bad("glTF", e.to_string()))?;
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let total = 12 + 8 + json.len() + 8 + b.bin.len();
    let total = u32::try_from(total).map_err(|_| bad("glTF", "the file exceeds 4 GiB".into()))?;
    let mut out = Vec::with_capacity(total as usize);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&total.to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(b.bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&b.bin);
    Ok(out)
}
