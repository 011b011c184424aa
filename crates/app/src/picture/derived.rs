//! What the views draw, computed by `blossom` and cached on the inputs: the composed curves
//! (Lasser 1991, Theorem 1/3: [`blossom::compose::compose`]), their deviation from F(K(t))
//! evaluated pointwise, the surface tessellations, and for free-form deformation the exact
//! deformed surfaces (Theorem 2/4) beside the common control-point-only approximation.
//!
//! Nothing is recomposed or approximated here: composed nets come from `blossom::compose`
//! through [`crate::document::compose`] (the compositions' one home, shared with the
//! headless renderer), points on them from `TensorMap::eval`.

pub use crate::document::compose::{
    ComposedCurve, compose_curve, compose_on_spline_surface, curve_inner, surface_map,
};
use crate::document::objects::tensor_object3;
use crate::document::{CurveNet, Document, SplineSurfaceNet, SurfaceNet};
use crate::format::ObjectJson;
use blossom::bernstein::bernstein_all;
use blossom::compose::{Deformer, InnerMap, Teaching};
use blossom::glam::DVec3;
use blossom::tensor::TensorMap;
use web_time::Instant;

/// Grid resolution of surface tessellations (per direction).
pub const SURFACE_GRID: usize = 32;

/// A tessellated surface: a (g+1)×(g+1) grid of points and normals, row-major in u.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    /// Grid size g (cells per direction).
    pub grid: usize,
    /// Points F(i/g, j/g) at `i*(g+1)+j`.
    pub points: Vec<DVec3>,
    /// Unit normals (from neighbouring grid points).
    pub normals: Vec<DVec3>,
}

/// One free-form deformation: the deformed embedded surfaces.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Deformed {
    /// Exact: lattice ∘ embedded surface (Lasser Theorem 2), tessellated.
    pub exact: Vec<Mesh>,
    /// Approximate: the embedded nets with each control point moved by the lattice.
    pub approx: Vec<Mesh>,
    /// Degrees of the exact composed surfaces.
    pub degrees: Vec<(usize, usize)>,
    /// max |exact − approx| over the grid points.
    pub approx_error: f64,
    /// Time to compose all patches, ms.
    pub compose_ms: f64,
    /// An error message if the lattice could not be used.
    pub error: Option<String>,
}

/// The editor's derived results — composed curves with their deviations, tessellations,
/// deformed FFD patches — computed in this one place from the document and cached on their
/// inputs: an entry is recomputed only when what it reads changes. The inspector, the status
/// bar and the views all read these same results.
#[derive(Debug, Default)]
pub struct Derived {
    curve_keys: Vec<Option<(SurfaceKey, CurveNet)>>,
    /// Per domain curve: its composition, or why there is none.
    pub curves: Vec<Result<ComposedCurve, String>>,
    surface_keys: Vec<Option<SurfaceKey>>,
    /// Per surface: its tessellation (empty for non-tensor surfaces).
    pub meshes: Vec<Mesh>,
    volume_keys: Vec<Option<(ObjectJson, Vec<ObjectJson>)>>,
    /// Per volume: the deformed surfaces.
    pub deformed: Vec<Deformed>,
    ffd: Vec<FfdCache>,
    /// Whether the FFD caches take the full matrix product every time (a benchmark baseline).
    full_recomposition: bool,
    teaching_key: Option<(SurfaceNet, CurveNet)>,
    /// The construction stages of the teaching view (Lasser's Figs. 2b–2f) of the curve it
    /// explains, or why there are none; `None` while the view is off or explains no curve
    /// ([`Derived::update_teaching`]).
    pub teaching: Option<Result<Teaching<DVec3>, String>>,
}

/// What a surface's cached entries depend on.
#[derive(Debug, Clone, PartialEq)]
pub enum SurfaceKey {
    /// A (rational) Bézier surface.
    Bezier(SurfaceNet),
    /// A (rational) B-spline surface.
    Spline(SplineSurfaceNet),
}

impl SurfaceKey {
    /// Surface `i` of `doc`, when it is a two-parameter tensor or B-spline surface.
    pub fn of(doc: &Document, i: usize) -> Option<SurfaceKey> {
        doc.surface_net(i)
            .map(SurfaceKey::Bezier)
            .or_else(|| doc.spline_surface(i).map(SurfaceKey::Spline))
    }
}

/// Tessellates a B-spline surface on a (g+1)² grid of its parameter domain (de Boor at
/// each grid point; rational nets projected).
pub fn tessellate_spline(s: &SplineSurfaceNet, g: usize) -> Result<Mesh, String> {
    let err = |e: blossom::Error| e.to_string();
    let ((u0, u1), (v0, v1)) = s.domain().ok_or("the knot vectors are too short")?;
    let net = s.homogeneous().map_err(err)?;
    let n = g + 1;
    let mut points = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let u = u0 + (u1 - u0) * i as f64 / g as f64;
            let v = v0 + (v1 - v0) * j as f64 / g as f64;
            let h = net.eval(&[u, v]).map_err(err)?;
            points.push(if h.w != 0.0 { h.project() } else { h.wp });
        }
    }
    let mut normals = Vec::new();
    grid_normals_into(&points, n, &mut normals);
    Ok(Mesh {
        grid: g,
        points,
        normals,
    })
}

/// Tessellates a two-parameter map on a (g+1)² grid: the Bernstein values of each grid
/// parameter are computed once (`bernstein_all`, Farin eq. (10)) and the net is contracted one
/// direction at a time on the homogeneous points — O(g·(l+1)(m+1) + g²(l+1)) per patch instead
/// of a de Casteljau evaluation per grid point.
pub fn tessellate(map: &TensorMap<DVec3>, g: usize) -> Mesh {
    let hom = map.homogeneous();
    let (l, m) = match hom.degree() {
        [l, m] => (*l, *m),
        _ => return Mesh::default(),
    };
    let pts = hom.points();
    let mut mesh = Mesh::default();
    tessellate_into(
        (l, m),
        pts.len(),
        |f| (pts[f].wp, pts[f].w),
        g,
        &mut TessScratch::default(),
        &mut mesh,
    );
    mesh
}

/// What [`tessellate_into`] reuses across calls: the Bernstein rows of the grid parameters per
/// degree (computed once per (degree, g)) and the partial contraction.
#[derive(Debug, Clone, Default)]
pub struct TessScratch {
    /// (degree, g, rows: `rows[i*(deg+1) + a]` = B_a^deg(i/g)).
    bases: Vec<(usize, usize, Vec<f64>)>,
    q: Vec<[f64; 4]>,
}

impl TessScratch {
    fn basis(&mut self, deg: usize, g: usize) -> usize {
        if let Some(k) = self.bases.iter().position(|b| b.0 == deg && b.1 == g) {
            return k;
        }
        let rows = (0..=g)
            .flat_map(|i| bernstein_all(deg, i as f64 / g as f64))
            .collect();
        self.bases.push((deg, g, rows));
        self.bases.len() - 1
    }
}

/// [`tessellate`] of the degree-(l, m) net of `count` homogeneous points, `hom(f)` = (w·p, w)
/// for control point f (row-major in u), into `mesh`, reusing its vectors and the tables of
/// `scratch`: the same arithmetic in the same order as [`tessellate`] (the homogeneous
/// contraction, then the projection).
pub fn tessellate_into(
    (l, m): (usize, usize),
    count: usize,
    hom: impl Fn(usize) -> (DVec3, f64),
    g: usize,
    scratch: &mut TessScratch,
    mesh: &mut Mesh,
) {
    let n = g + 1;
    mesh.grid = g;
    mesh.points.clear();
    mesh.normals.clear();
    if g == 0 || count != (l + 1) * (m + 1) {
        mesh.grid = 0;
        return;
    }
    let (ku, kv) = (scratch.basis(l, g), scratch.basis(m, g));
    let mut q = std::mem::take(&mut scratch.q);
    q.clear();
    q.resize((l + 1) * n, [0.0; 4]);
    // q[a][j] = Σ_b B_b^m(v_j) · P_{a,b}, on homogeneous points (w·p, w).
    let bv = &scratch.bases[kv].2;
    for a in 0..=l {
        for (j, bj) in bv.chunks_exact(m + 1).enumerate() {
            let mut acc = [0.0; 4];
            for (b, &c) in bj.iter().enumerate() {
                let (p, w) = hom(a * (m + 1) + b);
                acc[0] += p.x * c;
                acc[1] += p.y * c;
                acc[2] += p.z * c;
                acc[3] += w * c;
            }
            q[a * n + j] = acc;
        }
    }
    let bu = &scratch.bases[ku].2;
    for bi in bu.chunks_exact(l + 1) {
        for j in 0..n {
            let mut acc = [0.0; 4];
            for (a, &c) in bi.iter().enumerate() {
                let p = q[a * n + j];
                for k in 0..4 {
                    acc[k] += p[k] * c;
                }
            }
            mesh.points
                .push(DVec3::new(acc[0], acc[1], acc[2]) * (1.0 / acc[3]));
        }
    }
    scratch.q = q;
    grid_normals_into(&mesh.points, n, &mut mesh.normals);
}

fn grid_normals_into(points: &[DVec3], n: usize, normals: &mut Vec<DVec3>) {
    let at = |i: usize, j: usize| points[i * n + j];
    normals.clear();
    for i in 0..n {
        for j in 0..n {
            let du = at((i + 1).min(n - 1), j) - at(i.saturating_sub(1), j);
            let dv = at(i, (j + 1).min(n - 1)) - at(i, j.saturating_sub(1));
            let nrm = du.cross(dv);
            normals.push(if nrm.length() > 1e-14 {
                nrm.normalize()
            } else {
                DVec3::Z
            });
        }
    }
}

/// What [`deform`] keeps across calls for one volume (a drag of its lattice): the
/// [`Deformer`] (each patch's composition as a linear map of the lattice points, rank-1
/// updates when one point moved), the embedded patches parsed once, the composed nets and the
/// tessellation tables — so a drag frame parses nothing, allocates almost nothing and redoes
/// only what depends on the lattice.
#[derive(Debug, Clone)]
pub struct FfdCache {
    deformer: Deformer,
    /// The embedded objects the parsed patches below belong to.
    embedded: Option<Vec<ObjectJson>>,
    maps: Result<Vec<TensorMap<DVec3>>, String>,
    inners: Vec<InnerMap>,
    nets: Vec<(Vec<DVec3>, Vec<f64>)>,
    scratch: TessScratch,
    /// For the approximate FFD: the lattice degrees the weights below are for, and per
    /// embedded control point the tensor Bernstein values Π_d B_{I_d}^{l_d}(p_d) of every
    /// lattice point I (so that moving the control point by the lattice is one dot product).
    approx_degree: Vec<usize>,
    approx_basis: Vec<Vec<f64>>,
    moved: Vec<DVec3>,
}

impl Default for FfdCache {
    fn default() -> Self {
        FfdCache::new(true)
    }
}

impl FfdCache {
    /// An empty cache; `incremental`: whether the deformer may take rank-1 updates (see
    /// [`Deformer`]; `false` gives the full matrix product every call, a baseline).
    pub fn new(incremental: bool) -> Self {
        FfdCache {
            deformer: Deformer::with_linear_maps().incremental(incremental),
            embedded: None,
            maps: Ok(Vec::new()),
            inners: Vec::new(),
            nets: Vec::new(),
            scratch: TessScratch::default(),
            approx_degree: Vec::new(),
            approx_basis: Vec::new(),
            moved: Vec::new(),
        }
    }

    /// The tensor Bernstein values of the lattice (degrees `deg`, three directions) at every
    /// control point of every embedded patch, when not cached yet.
    fn approx_tables(&mut self, deg: &[usize]) {
        if self.approx_degree == deg {
            return;
        }
        self.approx_basis.clear();
        if let (Ok(maps), [l, m, n]) = (&self.maps, deg) {
            for map in maps {
                let mut b = Vec::new();
                for p in map.points() {
                    let (bx, by, bz) = (
                        bernstein_all(*l, p.x),
                        bernstein_all(*m, p.y),
                        bernstein_all(*n, p.z),
                    );
                    for x in &bx {
                        for y in &by {
                            b.extend(bz.iter().map(|z| x * y * z));
                        }
                    }
                }
                self.approx_basis.push(b);
            }
        }
        self.approx_degree = deg.to_vec();
    }

    fn parse(&mut self, embedded: &[ObjectJson]) {
        if self.embedded.as_deref() == Some(embedded) {
            return;
        }
        self.maps = embedded
            .iter()
            .enumerate()
            .map(|(k, e)| tensor_object3(&format!("embedded[{k}]"), e).map_err(|e| e.0))
            .collect();
        self.inners = match &self.maps {
            Ok(maps) => maps.iter().map(InnerMap::from_map).collect(),
            Err(_) => Vec::new(),
        };
        self.embedded = Some(embedded.to_vec());
        self.approx_degree.clear();
        self.approx_basis.clear();
    }
}

/// Deforms the embedded surfaces by the lattice: exactly (composition) and approximately.
/// The exact compositions go through the cache's [`Deformer`] (each patch's composition kept
/// as a linear map of the lattice points; a drag of one lattice point is a rank-1 update of
/// every composed net, O(S) per patch), then every composed net is tessellated on the
/// (g+1)² grid with cached Bernstein rows.
pub fn deform(
    lattice: &ObjectJson,
    embedded: &[ObjectJson],
    g: usize,
    cache: &mut FfdCache,
) -> Deformed {
    let mut out = Deformed::default();
    let lat = match tensor_object3("lattice", lattice) {
        Ok(l) => l,
        Err(e) => {
            out.error = Some(e.0);
            return out;
        }
    };
    cache.parse(embedded);
    cache.approx_tables(lat.degree());
    let maps = match &cache.maps {
        Ok(m) => m,
        Err(e) => {
            out.error = Some(e.clone());
            return out;
        }
    };
    let t0 = Instant::now();
    if let Err(e) = cache
        .deformer
        .points_into(&lat, &cache.inners, &mut cache.nets)
    {
        out.error = Some(e.to_string());
        return out;
    }
    out.compose_ms = t0.elapsed().as_secs_f64() * 1e3;
    // Lasser Theorem 2: a degree-N patch in a degree-(l, m, n) lattice has degree (l+m+n)·N.
    let r: usize = lat.degree().iter().sum();
    let hom_lat = lat.homogeneous().points().to_vec();
    out.exact.resize_with(maps.len(), Mesh::default);
    out.approx.resize_with(maps.len(), Mesh::default);
    for (k, (m, (pts, w))) in maps.iter().zip(&cache.nets).enumerate() {
        let [dl, dm] = *m.degree() else {
            continue;
        };
        let deg = (r * dl, r * dm);
        out.degrees.push(deg);
        let hom = |f: usize| {
            let wf = w.get(f).copied().unwrap_or(1.0);
            (pts[f] * wf, wf)
        };
        tessellate_into(
            deg,
            pts.len(),
            hom,
            g,
            &mut cache.scratch,
            &mut out.exact[k],
        );
        // The common approximation: move each control point of the embedded net by the
        // lattice (Σ_I B_I(p)·(w_I b_I, w_I), projected: the lattice at p), keep the net's
        // degree.
        let moved = &mut cache.moved;
        moved.clear();
        match cache.approx_basis.get(k) {
            Some(basis) if basis.len() == m.points().len() * hom_lat.len() => {
                for row in basis.chunks_exact(hom_lat.len()) {
                    let (mut wp, mut w) = (DVec3::ZERO, 0.0);
                    for (b, h) in row.iter().zip(&hom_lat) {
                        wp += h.wp * *b;
                        w += h.w * *b;
                    }
                    moved.push(wp * (1.0 / w));
                }
            }
            _ => moved.extend(
                m.points()
                    .iter()
                    .map(|p| lat.eval(&[p.x, p.y, p.z]).unwrap_or(*p)),
            ),
        }
        let mw = m.weights();
        let hom = |f: usize| {
            let wf = mw.as_ref().map_or(1.0, |w| w[f]);
            (moved[f] * wf, wf)
        };
        tessellate_into(
            (dl, dm),
            moved.len(),
            hom,
            g,
            &mut cache.scratch,
            &mut out.approx[k],
        );
        let (exact, approx) = (&out.exact[k], &out.approx[k]);
        for (a, b) in exact.points.iter().zip(&approx.points) {
            out.approx_error = out.approx_error.max((*a - *b).length());
        }
    }
    out
}

impl Derived {
    /// Brings every entry up to date with `doc`.
    pub fn update(&mut self, doc: &Document) {
        let ns = doc.surfaces.len();
        self.surface_keys.resize(ns, None);
        self.meshes.resize(ns, Mesh::default());
        for i in 0..ns {
            let key = SurfaceKey::of(doc, i);
            if self.surface_keys[i] != key {
                self.meshes[i] = match &key {
                    Some(SurfaceKey::Bezier(s)) => surface_map(s)
                        .ok()
                        .map(|m| tessellate(&m, SURFACE_GRID))
                        .unwrap_or_default(),
                    Some(SurfaceKey::Spline(s)) => {
                        tessellate_spline(s, SURFACE_GRID).unwrap_or_default()
                    }
                    None => Mesh::default(),
                };
                self.surface_keys[i] = key;
            }
        }
        let nc = doc.curves.len();
        self.curve_keys.resize(nc, None);
        self.curves.resize(nc, Err("not composed yet".to_string()));
        for i in 0..nc {
            let surface = doc.curves[i].surface;
            let key = match (SurfaceKey::of(doc, surface), doc.curve_net(i)) {
                (Some(s), Some(c)) => Some((s, c)),
                _ => None,
            };
            if self.curve_keys[i] != key || key.is_none() {
                self.curves[i] = match &key {
                    Some((SurfaceKey::Bezier(s), c)) => compose_curve(s, c),
                    Some((SurfaceKey::Spline(s), c)) => compose_on_spline_surface(s, c),
                    None => Err(
                        "the editor composes curves on Bézier and B-spline tensor surfaces"
                            .to_string(),
                    ),
                };
                self.curve_keys[i] = key;
            }
        }
        let nv = doc.volumes.len();
        self.volume_keys.resize(nv, None);
        self.deformed.resize(nv, Deformed::default());
        let incremental = !self.full_recomposition;
        self.ffd.resize_with(nv, || FfdCache::new(incremental));
        for i in 0..nv {
            let v = &doc.volumes[i];
            // Compare in place; clone only what changed (a drag changes the lattice only).
            let same = matches!(&self.volume_keys[i],
                Some((l, e)) if *l == v.lattice && *e == v.embedded);
            if !same {
                self.deformed[i] = deform(&v.lattice, &v.embedded, 10, &mut self.ffd[i]);
                match &mut self.volume_keys[i] {
                    Some((l, e)) => {
                        if *l != v.lattice {
                            l.clone_from(&v.lattice);
                        }
                        if *e != v.embedded {
                            e.clone_from(&v.embedded);
                        }
                    }
                    key => *key = Some((v.lattice.clone(), v.embedded.clone())),
                }
            }
        }
    }

    /// Brings [`Derived::teaching`] up to date: the construction of domain curve `curve` on
    /// its Bézier surface (Lasser 1991, §III: the blossom values of Figs. 2b–2f) while the
    /// document's teaching view is on, recomputed only when the surface or the curve changed.
    pub fn update_teaching(&mut self, doc: &Document, curve: Option<usize>) {
        let key = curve.filter(|_| doc.view.teaching.is_some()).and_then(|i| {
            Some((
                doc.surface_net(doc.curves.get(i)?.surface)?,
                doc.curve_net(i)?,
            ))
        });
        if key.is_none() {
            self.teaching = None;
        } else if self.teaching_key != key || self.teaching.is_none() {
            self.teaching = key.as_ref().map(|(s, c)| {
                let outer = surface_map(s)?;
                let inner: InnerMap = curve_inner(c)?;
                blossom::compose::teaching(&outer, &inner).map_err(|e| e.to_string())
            });
        }
        self.teaching_key = key;
    }

    /// The surface whose construction [`Derived::teaching`] holds.
    pub fn teaching_surface(&self) -> Option<&SurfaceNet> {
        self.teaching_key.as_ref().map(|(s, _)| s)
    }

    /// A cache whose free-form deformations take the full matrix product on every change
    /// (no rank-1 updates): the baseline of the frame benchmark.
    pub fn with_full_recomposition() -> Self {
        Derived {
            full_recomposition: true,
            ..Derived::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::format::Num;

    #[test]
    fn default_scene_composes_to_degree_18_on_the_surface() {
        let doc = Document::default_scene();
        let mut c = Derived::default();
        c.update(&doc);
        let k = c.curves[0].as_ref().unwrap();
        assert_eq!(k.degree, 18);
        assert_eq!(k.points.len(), 19);
        // The composition is exact: C(t) = F(K(t)) to rounding.
        assert!(k.deviation < 1e-12, "deviation {}", k.deviation);
        // Endpoints: C(0) = F(K(0)), independently from the surface net by de Casteljau.
        let s = doc.surface_net(0).unwrap();
        let f = surface_map(&s).unwrap();
        let k0 = doc.curve_net(0).unwrap().points[0];
        assert!((k.points[0] - f.eval(&[k0.x, k0.y]).unwrap()).length() < 1e-14);
        assert_eq!(c.meshes[0].points.len(), (SURFACE_GRID + 1).pow(2));
    }

    #[test]
    fn tessellation_matches_pointwise_evaluation() {
        // Rational bicubic × biquadratic net: grid points against TensorMap::eval (de Casteljau).
        let pts: Vec<DVec3> = (0..12)
            .map(|k| DVec3::new((k / 3) as f64, (k % 3) as f64, ((k * 7) % 5) as f64 * 0.3))
            .collect();
        let w: Vec<f64> = (0..12).map(|k| 1.0 + 0.2 * (k % 4) as f64).collect();
        let map = TensorMap::new(vec![3, 2], pts, Some(w)).unwrap();
        let g = 7;
        let mesh = tessellate(&map, g);
        for i in 0..=g {
            for j in 0..=g {
                let e = map
                    .eval(&[i as f64 / g as f64, j as f64 / g as f64])
                    .unwrap();
                assert!((mesh.points[i * (g + 1) + j] - e).length() < 1e-12);
            }
        }
    }

    /// The FFD vase, optionally with a rational lattice (weights 1 + 0.3·|cos f|).
    fn vase(rational: bool) -> Document {
        let path = format!("{}/../../assets/ffd-vase.json", env!("CARGO_MANIFEST_DIR"));
        let mut doc = Document::load(std::path::Path::new(&path)).unwrap();
        if rational && let ObjectJson::Tensor(t) = &mut doc.volumes[0].lattice {
            t.weights = Some(
                (0..t.points.len())
                    .map(|f| Num::Float(1.0 + 0.3 * (f as f64).cos().abs()))
                    .collect(),
            );
        }
        doc
    }

    fn max_diff(a: &[Mesh], b: &[Mesh]) -> (f64, f64) {
        let mut d: f64 = 0.0;
        let mut scale: f64 = 1.0;
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert_eq!(x.points.len(), y.points.len());
            for (p, q) in x.points.iter().zip(&y.points) {
                d = d.max((*p - *q).length());
                scale = scale.max(q.length());
            }
        }
        (d, scale)
    }

    #[test]
    fn ffd_drag_by_rank_one_updates_equals_full_recomposition() {
        for rational in [false, true] {
            let mut doc = vase(rational);
            let mut fast = Derived::default();
            let mut full = Derived::with_full_recomposition();
            fast.update(&doc);
            let ObjectJson::Tensor(t) = &doc.volumes[0].lattice else {
                unreachable!()
            };
            let (m, n) = (t.degree[1] + 1, t.degree[2] + 1);
            let index = (m + 1) * n + 1; // lattice point (1, 1, 1)
            let base: Vec<f64> = t.points[index].iter().map(Num::to_f64).collect();
            for k in 0..24 {
                let ObjectJson::Tensor(t) = &mut doc.volumes[0].lattice else {
                    unreachable!()
                };
                let a = k as f64 * 0.3;
                t.points[index] = vec![
                    Num::Float(base[0] + 0.1 * a.cos()),
                    Num::Float(base[1] + 0.1 * a.sin()),
                    Num::Float(base[2] + 0.05 * a.cos()),
                ];
                fast.update(&doc);
                full.update(&doc);
                let (f, g) = (&fast.deformed[0], &full.deformed[0]);
                assert!(f.error.is_none() && g.error.is_none());
                assert_eq!(f.degrees, g.degrees);
                let (d, scale) = max_diff(&f.exact, &g.exact);
                assert!(
                    d <= 1e-12 * scale,
                    "exact mesh, step {k}: {d:e} (scale {scale})"
                );
                let (d, scale) = max_diff(&f.approx, &g.approx);
                assert!(d <= 1e-12 * scale, "approx mesh, step {k}: {d:e}");
                assert!((f.approx_error - g.approx_error).abs() <= 1e-12 * scale);
            }
            // Independently of the composition: a deformed grid point is lattice(patch(u, v)).
            let d = &fast.deformed[0];
            let lattice = tensor_object3("lattice", &doc.volumes[0].lattice).unwrap();
            for (e, mesh) in doc.volumes[0].embedded.iter().zip(&d.exact) {
                let patch = tensor_object3("embedded", e).unwrap();
                let g = mesh.grid;
                let r: usize = lattice.degree().iter().sum();
                assert_eq!(d.degrees[0], (r * patch.degree()[0], r * patch.degree()[1]));
                for (i, j) in [(0, 0), (3, 7), (g, 2), (5, g)] {
                    let (u, v) = (i as f64 / g as f64, j as f64 / g as f64);
                    let q = patch.eval(&[u, v]).unwrap();
                    let want = lattice.eval(&[q.x, q.y, q.z]).unwrap();
                    let got = mesh.points[i * (g + 1) + j];
                    assert!((got - want).length() < 1e-10, "{got} vs {want}");
                }
            }
            // The approximation interpolates the moved corner control points: the lattice at
            // the embedded net's corners (de Casteljau, independently of the cached basis).
            for (e, mesh) in doc.volumes[0].embedded.iter().zip(&d.approx) {
                let patch = tensor_object3("embedded", e).unwrap();
                let (g, pts) = (mesh.grid, patch.points());
                let last = pts.len() - 1;
                for (f, at) in [(0, 0), (last, (g + 1) * (g + 1) - 1)] {
                    let want = lattice.eval(&[pts[f].x, pts[f].y, pts[f].z]).unwrap();
                    let got = mesh.points[at];
                    assert!((got - want).length() < 1e-12, "{got} vs {want}");
                }
            }
        }
    }

    #[test]
    fn tessellate_into_reuses_buffers_and_equals_tessellate() {
        let pts: Vec<DVec3> = (0..20)
            .map(|k| DVec3::new((k / 5) as f64, (k % 5) as f64, ((k * 3) % 7) as f64 * 0.2))
            .collect();
        let w: Vec<f64> = (0..20).map(|k| 1.0 + 0.1 * (k % 3) as f64).collect();
        let map = TensorMap::new(vec![3, 4], pts, Some(w)).unwrap();
        let want = tessellate(&map, 6);
        let hom = map.homogeneous();
        let h = hom.points();
        let mut scratch = TessScratch::default();
        let mut mesh = Mesh::default();
        for _ in 0..2 {
            tessellate_into(
                (3, 4),
                h.len(),
                |f| (h[f].wp, h[f].w),
                6,
                &mut scratch,
                &mut mesh,
            );
            assert_eq!(mesh, want);
        }
        // A net of the wrong size gives an empty mesh, not a panic.
        tessellate_into(
            (3, 3),
            h.len(),
            |f| (h[f].wp, h[f].w),
            6,
            &mut scratch,
            &mut mesh,
        );
        assert_eq!(mesh.grid, 0);
        assert!(mesh.points.is_empty());
    }
}
