//! The display list projected to pixels: the common input of the raster and SVG back ends.
//!
//! [`Frame::build`] lays out the title band (top) and caption band (bottom), maps the view
//! onto the remaining drawing area, projects every item, shades and depth-sorts triangles,
//! and lays out text as outlines. Both back ends then only paint [`Prim`]s in order, which is
//! what makes the PNG and the SVG of a scene the same picture.

use super::camera::CameraProjector;
use super::display_list::{Color, DisplayList, Item, LabelPlacement, Marker, Shading, View};
use super::text::{self, PathCmd};
use blossom::glam::{DVec2, DVec3};

/// Title text height in pixels.
pub const TITLE_SIZE: f32 = 16.0;
/// Caption text height in pixels.
pub const CAPTION_SIZE: f32 = 12.0;
/// Depth bias of lines and points in 3D, relative to the scene's bounding-box diagonal: a
/// line on a surface tessellated into ~32 cells per side is pulled in front of the triangles
/// it lies on (whose centroid depths differ from the line's by up to a cell size).
pub const DEPTH_BIAS: f64 = 0.04;
/// Margin around the drawing area and the text bands, in pixels.
pub const MARGIN: f32 = 8.0;

/// Options of a rendering.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderOptions {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Draw the list's title and caption (when it has them).
    pub titles: bool,
}

impl RenderOptions {
    /// `width` × `height` with titles.
    pub fn new(width: u32, height: u32) -> Self {
        RenderOptions {
            width,
            height,
            titles: true,
        }
    }
}

/// What [`Frame::build_with`] produces besides the defaults of [`Frame::build`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BuildFlags {
    /// Lay out text as glyph outlines (the raster and SVG need them; a window that draws
    /// text with its own fonts does not).
    pub text_outlines: bool,
    /// Emit the triangles of meshes (a window that draws meshes on the GPU leaves them out).
    pub meshes: bool,
    /// Width and height of the drawing area as floats (overrides `RenderOptions` for the
    /// mapping, so a window rectangle of fractional size maps exactly); `None`: the image size.
    pub area: Option<DVec2>,
    /// Margin around the drawing area in pixels (`None`: [`MARGIN`]).
    pub margin: Option<f32>,
    /// In 3D, paint points after every triangle and line (not depth-sorted): an editor's
    /// handles stay visible and pickable behind a surface.
    pub points_on_top: bool,
    /// Emit solid (not dashed) polylines (a window that draws them on the GPU with the
    /// meshes leaves them out).
    pub solid_lines: bool,
    /// Pixels at the top of the area that a window covers with its own header line: a
    /// legend band starts below them (the picture of a list without a legend is unchanged).
    pub header: f32,
}

impl Default for BuildFlags {
    fn default() -> Self {
        BuildFlags {
            text_outlines: true,
            meshes: true,
            area: None,
            margin: None,
            points_on_top: false,
            solid_lines: true,
            header: 0.0,
        }
    }
}

/// A primitive in pixel coordinates (y down).
#[derive(Debug, Clone, PartialEq)]
pub enum Prim {
    /// A filled triangle (already shaded).
    Triangle {
        /// Its corners.
        p: [DVec2; 3],
        /// Its colour.
        color: Color,
    },
    /// A stroked polyline with round joins and caps.
    Polyline {
        /// Its vertices (at least two).
        points: Vec<DVec2>,
        /// Stroke width.
        width: f32,
        /// Stroke colour.
        color: Color,
        /// Closed?
        closed: bool,
        /// Dashed?
        dashed: bool,
    },
    /// A point marker: a filled disc (or square) with an outline, a ring or a cross.
    Disc {
        /// Centre.
        centre: DVec2,
        /// Radius.
        radius: f32,
        /// Fill colour (the stroke colour of a ring or a cross).
        fill: Color,
        /// Outline colour (1 px; a ring's centre).
        outline: Color,
        /// The shape.
        marker: Marker,
    },
    /// Text: as filled outlines (`path`, empty without [`BuildFlags::text_outlines`]) and as
    /// the string with its placement, for back ends with their own fonts.
    Text {
        /// The outline path.
        path: Vec<PathCmd>,
        /// Fill colour.
        color: Color,
        /// The text.
        text: String,
        /// The reference point: `align` decides where it is on the line; y is the baseline.
        anchor: DVec2,
        /// Text height in pixels.
        size: f32,
        /// 0 left, 0.5 centre, 1 right.
        align: f32,
    },
}

/// A projected picture: size, background, and primitives in painting order.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Background colour.
    pub background: Color,
    /// Primitives, back to front.
    pub prims: Vec<Prim>,
    /// The mapping from world to pixel coordinates that was used (for picking).
    pub mapper: ViewMapper,
    /// The drawing area between the title band and the caption band: top-left corner and
    /// size, in pixels.
    pub area: (DVec2, DVec2),
    /// The rows `[top, bottom)` that the picture may paint: the image's full height, less the
    /// title and legend bands above and the caption band below where they are drawn.
    pub picture_rows: (f32, f32),
    /// How many of the leading `prims` belong to the picture and are clipped to
    /// `picture_rows` (the rest are the bands' text and markers), so that geometry reaching
    /// past the drawing area never covers the title or the caption.
    pub clipped: usize,
}

/// How the view maps world points into the drawing area.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ViewMapper {
    /// A 2D view: pixel = centre_px + scale·(p − centre_world), y flipped.
    Plane {
        /// World point at the centre of the area.
        centre_world: DVec2,
        /// Pixel centre of the area.
        centre_px: DVec2,
        /// Pixels per world unit.
        scale: f64,
    },
    /// A 3D view through a prepared camera.
    Camera(CameraProjector),
}

impl ViewMapper {
    /// The mapper of `view` for the drawing area with top-left `origin` and size `size`.
    pub fn new(view: &View, origin: DVec2, size: DVec2) -> Self {
        match view {
            View::Plane { min, max } => {
                let extent = (*max - *min).abs().max(DVec2::splat(1e-12));
                let scale = (size.x / extent.x).min(size.y / extent.y);
                ViewMapper::Plane {
                    centre_world: (*min + *max) * 0.5,
                    centre_px: origin + size * 0.5,
                    scale: if scale.is_finite() && scale > 0.0 {
                        scale
                    } else {
                        1.0
                    },
                }
            }
            View::Camera(cam) => ViewMapper::Camera(CameraProjector::new(cam, origin, size)),
        }
    }

    /// Pixel position and depth (0 in 2D), `None` if not visible (behind the camera, not
    /// finite).
    pub fn map(&self, p: DVec3) -> Option<(DVec2, f64)> {
        let r = match self {
            ViewMapper::Plane {
                centre_world,
                centre_px,
                scale,
            } => {
                let d = (p.truncate() - *centre_world) * *scale;
                Some((*centre_px + DVec2::new(d.x, -d.y), 0.0))
            }
            ViewMapper::Camera(proj) => proj.project(p),
        };
        r.filter(|(q, d)| q.is_finite() && d.is_finite())
    }

    /// The world displacement that moves a point at depth `depth` by `delta` pixels on the
    /// screen: in the plane facing the camera (2D: in the xy-plane). With `along_view`, the
    /// vertical component of `delta` moves along the viewing direction instead (an upward
    /// drag moves away from the viewer).
    pub fn unproject_delta(&self, delta: DVec2, depth: f64, along_view: bool) -> DVec3 {
        match self {
            ViewMapper::Plane { scale, .. } => DVec3::new(delta.x, -delta.y, 0.0) / *scale,
            ViewMapper::Camera(proj) => proj.unproject_delta(delta, depth, along_view),
        }
    }

    /// Whether this is a 3D view.
    pub fn is_3d(&self) -> bool {
        matches!(self, ViewMapper::Camera(_))
    }
}

/// The colour of a triangle (or, on the GPU, of a pixel) of a mesh with base colour `base`
/// shaded by `shading`, for the unit normal `n` in camera coordinates (see [`Shading`]).
/// In a 2D view (no camera) every shading is flat.
pub fn shade(shading: Shading, base: Color, n: DVec3, proj: Option<&CameraProjector>) -> Color {
    let Some(proj) = proj else { return base };
    let n = if n.is_finite() { n } else { DVec3::ZERO };
    match shading {
        Shading::Flat => base,
        Shading::Lambert => base.scaled(proj.lambert_normal(n)),
        Shading::Zebra { stripes } => {
            // r = 2(n·v)n − v with v = (0, 0, 1).
            let r = n * (2.0 * n.z) - DVec3::Z;
            let phi = r.y.atan2(r.z);
            let k = (stripes.max(1) as f64 * phi / std::f64::consts::PI).floor() as i64;
            let light = proj.lambert_normal(n);
            if k.rem_euclid(2) == 0 {
                Color::rgb(245, 245, 245)
                    .scaled(0.55 + 0.45 * light)
                    .with_alpha(base.a)
            } else {
                Color::rgb(25, 25, 30).with_alpha(base.a)
            }
        }
        Shading::Isophote { bands } => {
            let c = proj.light_dot(n).abs();
            let k = (bands.max(1) as f64 * c).floor() as i64;
            let f = proj.lambert_normal(n);
            if k.rem_euclid(2) == 0 {
                base.scaled(f)
            } else {
                base.scaled(0.45 * f)
            }
        }
    }
}

impl Frame {
    /// Projects `list` for an image of the size in `opts` (text as outlines, meshes
    /// included).
    pub fn build(list: &DisplayList, opts: &RenderOptions) -> Frame {
        Frame::build_with(list, opts, &BuildFlags::default())
    }

    /// Projects `list` with the choices in `flags`.
    pub fn build_with(list: &DisplayList, opts: &RenderOptions, flags: &BuildFlags) -> Frame {
        let (w, h) = match flags.area {
            Some(a) => (a.x as f32, a.y as f32),
            None => (opts.width as f32, opts.height as f32),
        };
        let margin = flags.margin.unwrap_or(MARGIN).max(0.0);
        let mut prims = Vec::new();
        let mut text_prims = Vec::new();
        let text_prim = |t: &str, size: f32, x: f32, y: f32, align: f32, color: Color| {
            text_prim(flags.text_outlines, t, size, x, y, align, color)
        };

        let Bands {
            top,
            bottom,
            ink_above,
            ink_below,
        } = text_bands(list, opts, flags, (w, h), margin, &mut text_prims);
        let origin = DVec2::new(margin as f64, top as f64);
        let size = DVec2::new(
            (w - 2.0 * margin).max(1.0) as f64,
            (bottom - top).max(1.0) as f64,
        );

        let mapper = ViewMapper::new(&list.view, origin, size);
        let projector = match &mapper {
            ViewMapper::Camera(p) => Some(p),
            ViewMapper::Plane { .. } => None,
        };

        // Triangles first, depth-sorted (far first) in 3D; the sort is stable, so 2D meshes
        // keep list order.
        let mut tris = if flags.meshes {
            mesh_triangles(list, &mapper, projector)
        } else {
            Vec::new()
        };
        // In 3D, curves and points are depth-sorted with the triangles too (segment by
        // segment), pulled towards the camera by a small bias so that lines lying on a surface
        // stay in front of the triangles they lie on; in 2D they are painted after the
        // triangles in list order.
        let three_d = mapper.is_3d();
        let bias = if three_d {
            list.bounds()
                .map_or(0.0, |(lo, hi)| DEPTH_BIAS * (hi - lo).length())
        } else {
            0.0
        };
        let mut overlay: Vec<Prim> = Vec::new();
        let mut on_top: Vec<Prim> = Vec::new();
        let mut emit = |depth: f64, prim: Prim| {
            if three_d && flags.points_on_top && matches!(prim, Prim::Disc { .. }) {
                on_top.push(prim);
            } else if three_d {
                tris.push((depth - bias, prim));
            } else {
                overlay.push(prim);
            }
        };

        // Labels are collected for the end, and placed apart from each other there.
        let mut pending: Vec<PendingLabel> = Vec::new();
        for item in &list.items {
            match item {
                Item::Polyline { dashed: false, .. } if !flags.solid_lines => {}
                Item::Polyline {
                    points,
                    width,
                    color,
                    closed,
                    dashed,
                } => polyline_prims(
                    points,
                    (*width, *color, *dashed),
                    *closed,
                    &mapper,
                    &mut emit,
                ),
                Item::Point {
                    pos,
                    radius,
                    color,
                    marker,
                } => {
                    if let Some((c, d)) = mapper.map(*pos) {
                        emit(
                            d,
                            Prim::Disc {
                                centre: c,
                                radius: *radius,
                                fill: *color,
                                outline: match marker {
                                    Marker::Ring => Color::rgb(250, 250, 252),
                                    _ => Color::rgb(25, 25, 35),
                                },
                                marker: *marker,
                            },
                        );
                    }
                }
                Item::Label {
                    pos,
                    text: t,
                    size,
                    color,
                    placement,
                } => {
                    if let Some((c, _)) = mapper.map(*pos) {
                        pending.push(PendingLabel {
                            anchor: c,
                            text: t,
                            size: *size,
                            color: *color,
                            placement: *placement,
                        });
                    }
                }
                Item::Mesh { .. } => {}
            }
        }
        let labels = placed_labels(&pending, (opts.width as f32, opts.height as f32), text_prim);
        prims.extend(far_to_near(tris));
        prims.extend(overlay);
        prims.extend(on_top);
        prims.extend(labels);
        let clipped = prims.len();
        prims.extend(text_prims);
        let picture_rows = (
            ink_above.map_or(0.0, |y| y + 1.0),
            ink_below.map_or(h, |y| y - 1.0),
        );
        Frame {
            width: opts.width,
            height: opts.height,
            background: list.background,
            prims,
            mapper,
            area: (origin, size),
            picture_rows,
            clipped,
        }
    }
}

/// Where the picture goes between the text bands, and the ink of those bands.
struct Bands {
    /// The picture's top and bottom rows.
    top: f32,
    bottom: f32,
    /// The lowest row of ink of the bands above the picture and the highest below it: the
    /// picture is clipped there (`Frame::picture_rows`), not at the drawing area, so that a
    /// handle on the area's edge keeps its whole disc.
    ink_above: Option<f32>,
    ink_below: Option<f32>,
}

/// The text bands around the picture: the title above, the caption below (with
/// `opts.titles`), and the legend's entries side by side, wrapped, at the top of the
/// picture. Their primitives go to `text_prims`.
fn text_bands(
    list: &DisplayList,
    opts: &RenderOptions,
    flags: &BuildFlags,
    (w, h): (f32, f32),
    margin: f32,
    text_prims: &mut Vec<Prim>,
) -> Bands {
    let text_prim = |t: &str, size: f32, x: f32, y: f32, align: f32, color: Color| {
        text_prim(flags.text_outlines, t, size, x, y, align, color)
    };
    let mut top = margin;
    let mut bottom = h - margin;
    let (mut ink_above, mut ink_below): (Option<f32>, Option<f32>) = (None, None);
    if opts.titles {
        if let Some(title) = list.title.as_deref().filter(|t| !t.is_empty()) {
            let baseline = top + text::ascent(TITLE_SIZE);
            text_prims.push(text_prim(
                title,
                TITLE_SIZE,
                margin,
                baseline,
                0.0,
                Color::INK,
            ));
            ink_above = Some(top + TITLE_SIZE);
            top += TITLE_SIZE * 1.35;
        }
        if let Some(caption) = list.caption.as_deref().filter(|t| !t.is_empty()) {
            let lines = text::wrap(caption, CAPTION_SIZE, w - 2.0 * margin);
            let line_h = CAPTION_SIZE * 1.3;
            let first = bottom - line_h * lines.len() as f32;
            for (i, line) in lines.iter().enumerate() {
                let baseline = first + line_h * i as f32 + text::ascent(CAPTION_SIZE);
                text_prims.push(text_prim(
                    line,
                    CAPTION_SIZE,
                    margin,
                    baseline,
                    0.0,
                    Color::rgb(70, 70, 85),
                ));
            }
            ink_below = Some(first);
            bottom = first - margin * 0.5;
        }
    }
    // The legend: entries side by side, wrapped, in a band at the top of the picture.
    if !list.legend.is_empty() {
        const SIZE: f32 = 11.0;
        const R: f32 = 4.0;
        // A window's fonts run up to a tenth wider than the frame's: space for them.
        const ROOM: f32 = 1.15;
        let line_h = SIZE * 1.45;
        top += flags.header.max(0.0);
        let left = margin.max(6.0);
        let (mut x, mut row) = (left, 0usize);
        for e in &list.legend {
            let width = 2.0 * R + 5.0 + ROOM * text::measure(&e.text, SIZE);
            if x > left && x + width > w - left {
                x = left;
                row += 1;
            }
            let mid = top + line_h * (row as f32 + 0.5);
            text_prims.push(Prim::Disc {
                centre: DVec2::new((x + R) as f64, mid as f64),
                radius: R,
                fill: e.color,
                outline: match e.marker {
                    Marker::Ring => list.background,
                    _ => Color::rgb(25, 25, 35),
                },
                marker: e.marker,
            });
            let baseline = mid + 0.5 * text::ascent(SIZE) - 0.5;
            text_prims.push(text_prim(
                &e.text,
                SIZE,
                x + 2.0 * R + 5.0,
                baseline,
                0.0,
                e.color,
            ));
            x += width + 14.0;
        }
        top += line_h * (row + 1) as f32 + 2.0;
        ink_above = Some(top - 2.0);
    }
    Bands {
        top,
        bottom,
        ink_above,
        ink_below,
    }
}

/// The primitives of one polyline: in 3D segment by segment, each at its mean depth (so that
/// curves sort with the triangles); in 2D as runs of visible vertices, cut where a vertex does
/// not map.
fn polyline_prims(
    points: &[DVec3],
    (width, color, dashed): (f32, Color, bool),
    closed: bool,
    mapper: &ViewMapper,
    emit: &mut impl FnMut(f64, Prim),
) {
    let line = |pts: Vec<DVec2>, closed: bool| Prim::Polyline {
        points: pts,
        width,
        color,
        closed,
        dashed,
    };
    let mapped: Vec<Option<(DVec2, f64)>> = points.iter().map(|&p| mapper.map(p)).collect();
    if mapper.is_3d() {
        let n = mapped.len();
        let pairs = if closed && n > 2 {
            n
        } else {
            n.saturating_sub(1)
        };
        for i in 0..pairs {
            if let (Some((a, da)), Some((b, db))) = (mapped[i], mapped[(i + 1) % n]) {
                emit(0.5 * (da + db), line(vec![a, b], false));
            }
        }
        return;
    }
    let all_visible = mapped.iter().all(Option::is_some);
    let mut run: Vec<DVec2> = Vec::new();
    for m in &mapped {
        match m {
            Some((q, _)) => run.push(*q),
            None => {
                if run.len() >= 2 {
                    emit(0.0, line(std::mem::take(&mut run), false));
                }
                run.clear();
            }
        }
    }
    if run.len() >= 2 {
        emit(0.0, line(run, closed && all_visible));
    }
}

/// The labels placed apart from each other in a picture of `area` pixels
/// ([`arrange_labels`]), each with its leader line where it was moved away from its anchor;
/// a label with no room is left out.
fn placed_labels(
    pending: &[PendingLabel],
    area: (f32, f32),
    text_prim: impl Fn(&str, f32, f32, f32, f32, Color) -> Prim,
) -> Vec<Prim> {
    let mut labels = Vec::new();
    for (l, placed) in pending.iter().zip(arrange_labels(pending, area)) {
        let Some(placed) = placed else {
            continue;
        };
        if let Some((from, to)) = placed.leader {
            labels.push(Prim::Polyline {
                points: vec![from, to],
                width: LEADER_WIDTH,
                color: LEADER_COLOR,
                closed: false,
                dashed: false,
            });
        }
        labels.push(text_prim(
            l.text,
            l.size,
            placed.x,
            placed.y,
            placed.align,
            l.color,
        ));
    }
    labels
}

/// The primitives far first (painter's algorithm). The (depth, index) keys are sorted, not
/// the primitives; the sort is stable, so equal depths keep their order.
fn far_to_near(tris: Vec<(f64, Prim)>) -> impl Iterator<Item = Prim> {
    let mut order: Vec<(f64, u32)> = tris
        .iter()
        .enumerate()
        .map(|(i, t)| (t.0, i as u32))
        .collect();
    order.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut slots: Vec<Option<Prim>> = tris.into_iter().map(|(_, p)| Some(p)).collect();
    order
        .into_iter()
        .filter_map(move |(_, i)| slots[i as usize].take())
}

/// A text primitive at baseline (x, y), `align` 0 left, 0.5 centre, 1 right; with `outlines`
/// its glyph outlines are laid out in the shipped font.
fn text_prim(outlines: bool, t: &str, size: f32, x: f32, y: f32, align: f32, color: Color) -> Prim {
    Prim::Text {
        path: if outlines {
            text::layout(t, size, x, y, align)
        } else {
            Vec::new()
        },
        color,
        text: t.to_string(),
        anchor: DVec2::new(x as f64, y as f64),
        size,
        align,
    }
}

/// The triangles of every mesh item, mapped to the picture and shaded, each with its depth
/// (the mean of its vertices' depths; 0 in 2D) for the painter's sort.
fn mesh_triangles(
    list: &DisplayList,
    mapper: &ViewMapper,
    projector: Option<&CameraProjector>,
) -> Vec<(f64, Prim)> {
    let mut tris: Vec<(f64, Prim)> = Vec::new();
    // Each mesh vertex is mapped once (not once per triangle that uses it).
    let mut mapped_vertices: Vec<Option<(DVec2, f64)>> = Vec::new();
    for item in &list.items {
        if let Item::Mesh {
            positions,
            normals,
            triangles,
            color,
            shading,
        } = item
        {
            mapped_vertices.clear();
            mapped_vertices.extend(positions.iter().map(|&p| mapper.map(p)));
            tris.reserve(triangles.len());
            for t in triangles {
                let idx = t.map(|i| i as usize);
                if idx.iter().any(|&i| i >= positions.len()) {
                    continue;
                }
                let v = idx.map(|i| positions[i]);
                let [Some(m0), Some(m1), Some(m2)] = idx.map(|i| mapped_vertices[i]) else {
                    continue;
                };
                let shaded = match projector {
                    Some(proj) if *shading != Shading::Flat => {
                        let n = normals
                            .as_ref()
                            .and_then(|ns| {
                                let s = idx
                                    .iter()
                                    .map(|&i| ns.get(i).copied())
                                    .sum::<Option<DVec3>>()?;
                                s.try_normalize()
                            })
                            .or_else(|| (v[1] - v[0]).cross(v[2] - v[0]).try_normalize())
                            .unwrap_or(DVec3::ZERO);
                        shade(*shading, *color, proj.normal_to_camera(n), Some(proj))
                    }
                    _ => *color,
                };
                let depth = (m0.1 + m1.1 + m2.1) / 3.0;
                tris.push((
                    depth,
                    Prim::Triangle {
                        p: [m0.0, m1.0, m2.0],
                        color: shaded,
                    },
                ));
            }
        }
    }
    tris
}

/// A label waiting for its place: the projected anchor point and what to write there.
struct PendingLabel<'a> {
    anchor: DVec2,
    text: &'a str,
    size: f32,
    color: Color,
    placement: LabelPlacement,
}

/// Where a label was put: its text anchor (`x`, baseline `y`) with the alignment to draw it
/// with, and the leader line from its anchor point to the text where the text had to move
/// away from the point.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PlacedLabel {
    x: f32,
    y: f32,
    align: f32,
    leader: Option<(DVec2, DVec2)>,
}

/// Width of a leader line in pixels.
const LEADER_WIDTH: f32 = 0.8;
/// Colour of a leader line: a quiet grey, so that it reads as a pointer and not as geometry.
const LEADER_COLOR: Color = Color::rgb(120, 120, 132);

/// Places labels so that no two overlap and each lies inside the image of size `(w, h)`.
///
/// Greedy, in the order of the display list (deterministic): a label keeps the place its
/// [`LabelPlacement`] asks for when that place is free. Otherwise the eight places around
/// its anchor point (upper right, upper left, lower right, lower left, right, left, above,
/// below) are tried at a gap of 6 px, then in rings further out (one and a half text heights
/// apart); the first free one wins, and a place outside the first ring gets a leader line
/// from the anchor point to the nearest point of the text's box. "Free" means: clear of every
/// label placed before and of every other label's anchor point (so a name never covers the
/// point that another name belongs to). A label with no free place within the rings keeps its
/// own place. Every place is first moved inside the image ([`keep_inside`]).
///
/// The same text at the same point (within half a pixel) is written once: a picture that
/// names a control point twice (the net and a construction drawn over it) keeps the last,
/// which is drawn on top, and gets `None` for the others instead of copies pushed aside.
fn arrange_labels(labels: &[PendingLabel], (w, h): (f32, f32)) -> Vec<Option<PlacedLabel>> {
    /// Half the side of the square kept clear around each anchor point.
    const POINT_CLEAR: f32 = 3.0;
    /// The gap between an anchor point and its text in the first ring.
    const GAP: f32 = 6.0;
    const RINGS: usize = 4;
    let boxes_of = |l: &PendingLabel, x: f32, y: f32, align: f32| {
        let width = text::measure(l.text, l.size);
        let left = x - align * width;
        let top = y - text::ascent(l.size);
        [left, top, left + width, top + l.size]
    };
    let overlaps = |a: &[f32; 4], b: &[f32; 4]| {
        a[0] < b[2] + 1.0 && b[0] < a[2] + 1.0 && a[1] < b[3] + 1.0 && b[1] < a[3] + 1.0
    };
    let point_box = |p: DVec2| {
        let (x, y) = (p.x as f32, p.y as f32);
        [
            x - POINT_CLEAR,
            y - POINT_CLEAR,
            x + POINT_CLEAR,
            y + POINT_CLEAR,
        ]
    };
    let mut placed_boxes: Vec<[f32; 4]> = Vec::with_capacity(labels.len());
    let mut out = Vec::with_capacity(labels.len());
    for (i, l) in labels.iter().enumerate() {
        let repeat = labels[i + 1..]
            .iter()
            .any(|o| o.text == l.text && (o.anchor - l.anchor).length() < 0.5);
        if repeat {
            out.push(None);
            continue;
        }
        let (ax, ay) = (l.anchor.x as f32, l.anchor.y as f32);
        let is_free = |b: &[f32; 4]| {
            placed_boxes.iter().all(|p| !overlaps(p, b))
                && labels
                    .iter()
                    .enumerate()
                    .all(|(j, o)| j == i || !overlaps(&point_box(o.anchor), b))
        };
        let fit = |x: f32, y: f32, align: f32| keep_inside(l.text, l.size, x, y, align, (w, h));
        // The label's own place first.
        let (x0, y0) = fit(
            ax + l.placement.offset.0,
            ay + l.placement.offset.1,
            l.placement.align,
        );
        let own = boxes_of(l, x0, y0, l.placement.align);
        let mut chosen = PlacedLabel {
            x: x0,
            y: y0,
            align: l.placement.align,
            leader: None,
        };
        if !is_free(&own) {
            let width = text::measure(l.text, l.size);
            let asc = text::ascent(l.size);
            let step = 1.5 * l.size;
            'rings: for ring in 0..RINGS {
                let g = GAP + ring as f32 * step;
                // (left, baseline) of the text box for each direction.
                let places = [
                    (ax + g, ay - g),
                    (ax - g - width, ay - g),
                    (ax + g, ay + g + asc),
                    (ax - g - width, ay + g + asc),
                    (ax + g, ay + asc - 0.5 * l.size),
                    (ax - g - width, ay + asc - 0.5 * l.size),
                    (ax - 0.5 * width, ay - g),
                    (ax - 0.5 * width, ay + g + asc),
                ];
                for (left, base) in places {
                    let (x, y) = fit(left, base, 0.0);
                    let b = boxes_of(l, x, y, 0.0);
                    if is_free(&b) {
                        let leader = (ring > 0).then(|| {
                            let near = DVec2::new(
                                ax.clamp(b[0], b[2]) as f64,
                                ay.clamp(b[1], b[3]) as f64,
                            );
                            (l.anchor, near)
                        });
                        chosen = PlacedLabel {
                            x,
                            y,
                            align: 0.0,
                            leader,
                        };
                        break 'rings;
                    }
                }
            }
        }
        placed_boxes.push(boxes_of(l, chosen.x, chosen.y, chosen.align));
        out.push(Some(chosen));
    }
    out
}

/// The anchor (`x`, baseline `y`) of a label moved just enough that the whole text lies
/// inside the image of size `(w, h)` with a 2-pixel border: a label at the edge of a view (a
/// legend, a control point's name) is shifted in, never cut off. A label wider than the
/// image keeps its left end inside.
fn keep_inside(t: &str, size: f32, x: f32, y: f32, align: f32, (w, h): (f32, f32)) -> (f32, f32) {
    const BORDER: f32 = 2.0;
    let width = text::measure(t, size);
    let left = x - align * width;
    let dx = if left + width > w - BORDER {
        (w - BORDER - (left + width)).max(BORDER - left)
    } else if left < BORDER {
        BORDER - left
    } else {
        0.0
    };
    let top = y - text::ascent(size);
    let dy = if y > h - BORDER {
        h - BORDER - y
    } else if top < BORDER {
        BORDER - top
    } else {
        0.0
    };
    (x + dx, y + dy)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Camera;

    /// Labels are shifted into the image, never cut off; a label inside stays where it is.
    #[test]
    fn labels_stay_inside_the_image() {
        let mut list = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        for p in [
            DVec2::new(1.0, 0.5),
            DVec2::new(0.0, 1.0),
            DVec2::new(0.5, 0.0),
            DVec2::new(0.5, 0.5),
        ] {
            list.label(p, "a long label b₂₂");
        }
        let opts = RenderOptions {
            titles: false,
            ..RenderOptions::new(200, 200)
        };
        let f = Frame::build(&list, &opts);
        let texts: Vec<(DVec2, f32, String)> = f
            .prims
            .iter()
            .filter_map(|p| match p {
                Prim::Text {
                    anchor, size, text, ..
                } => Some((*anchor, *size, text.clone())),
                _ => None,
            })
            .collect();
        assert_eq!(texts.len(), 4);
        for (a, size, t) in &texts {
            let w = text::measure(t, *size) as f64;
            assert!(
                a.x >= 2.0 - 1e-3 && a.x + w <= 198.0 + 1e-3,
                "{a} width {w}"
            );
            assert!(
                a.y <= 198.0 + 1e-3 && a.y - text::ascent(*size) as f64 >= 2.0 - 1e-3,
                "{a}"
            );
        }
        // A label with room is where the placement puts it: 6 px right of and 6 px above
        // the centre of the 200 × 200 image.
        let mut alone = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        alone.label(DVec2::new(0.5, 0.5), "b₂₂");
        let f = Frame::build(&alone, &opts);
        let mid = match &f.prims[..] {
            [Prim::Text { anchor, .. }] => *anchor,
            other => panic!("{other:?}"),
        };
        let centre = f.mapper.map(DVec3::new(0.5, 0.5, 0.0)).unwrap().0;
        assert!(
            (mid - (centre + DVec2::new(6.0, -6.0))).length() < 1e-3,
            "{mid} vs {centre}"
        );
    }

    /// Texts and boxes `[left, top, right, bottom]` of a frame's labels, with the frame's own
    /// font metrics.
    fn label_boxes(f: &Frame) -> Vec<(String, [f64; 4])> {
        f.prims
            .iter()
            .filter_map(|p| match p {
                Prim::Text {
                    anchor,
                    size,
                    text: t,
                    align,
                    ..
                } => {
                    let w = text::measure(t, *size) as f64;
                    let left = anchor.x - *align as f64 * w;
                    let top = anchor.y - text::ascent(*size) as f64;
                    Some((t.clone(), [left, top, left + w, top + *size as f64]))
                }
                _ => None,
            })
            .collect()
    }

    /// Labels crowded around one spot (Lasser's teaching view puts "1/6", "b₀₂" and "4/6"
    /// within a few pixels) are placed apart, none covers another label's point, and those
    /// that had to move out of the first ring point back to their anchor with a leader line
    /// that ends on their text. A label with room keeps exactly its own place, and a name
    /// written twice at one point is drawn once.
    #[test]
    fn crowded_labels_are_placed_apart_with_leader_lines() {
        let mut list = DisplayList::plane(DVec2::ZERO, DVec2::ONE);
        let anchors: Vec<DVec2> = (0..7)
            .map(|k| DVec2::new(0.5 + 0.004 * k as f64, 0.5 - 0.003 * k as f64))
            .collect();
        let name = |k: usize| format!("b{}{} = {}/6", k, k + 1, k);
        for (k, a) in anchors.iter().enumerate() {
            list.label(*a, name(k));
        }
        list.label(DVec2::new(0.05, 0.05), "alone");
        list.label(anchors[3], name(3));
        let opts = RenderOptions {
            titles: false,
            ..RenderOptions::new(400, 400)
        };
        let f = Frame::build(&list, &opts);
        let boxes = label_boxes(&f);
        assert_eq!(boxes.len(), 8, "{boxes:?}");
        for i in 0..boxes.len() {
            for j in 0..i {
                let (a, b) = (boxes[i].1, boxes[j].1);
                let apart = a[2] <= b[0] || b[2] <= a[0] || a[3] <= b[1] || b[3] <= a[1];
                assert!(apart, "labels {i} and {j} overlap: {a:?} {b:?}");
            }
        }
        let pts: Vec<DVec2> = anchors
            .iter()
            .map(|a| f.mapper.map(a.extend(0.0)).unwrap().0)
            .collect();
        for (t, b) in &boxes {
            for (j, p) in pts.iter().enumerate() {
                let covers = p.x > b[0] && p.x < b[2] && p.y > b[1] && p.y < b[3];
                assert!(*t == name(j) || !covers, "label {t} covers point {j}");
            }
        }
        let leaders: Vec<[DVec2; 2]> = f
            .prims
            .iter()
            .filter_map(|p| match p {
                Prim::Polyline { points, color, .. } if *color == LEADER_COLOR => {
                    Some([points[0], points[1]])
                }
                _ => None,
            })
            .collect();
        assert!(
            !leaders.is_empty(),
            "seven labels in one spot need leader lines"
        );
        for [from, to] in &leaders {
            assert!(pts.iter().any(|p| (*p - *from).length() < 1e-6), "{from}");
            let on_a_box = boxes.iter().any(|(_, b)| {
                to.x >= b[0] - 1e-3
                    && to.x <= b[2] + 1e-3
                    && to.y >= b[1] - 1e-3
                    && to.y <= b[3] + 1e-3
            });
            assert!(on_a_box, "leader ends at {to}, on no label");
        }
        // The lone label: 6 px right of its point, as asked.
        let alone = f.mapper.map(DVec3::new(0.05, 0.05, 0.0)).unwrap().0;
        let b = boxes.iter().find(|(t, _)| t == "alone").unwrap().1;
        assert!((b[0] - (alone.x + 6.0)).abs() < 1e-3, "{b:?} {alone}");
    }

    /// The legend lies in its own band above the picture: its markers and texts are above
    /// every point of the picture, wrapped into rows that fit the width, in the list's order,
    /// with the marker shapes asked for.
    #[test]
    fn the_legend_has_a_band_of_its_own() {
        let mut list = DisplayList::plane(DVec2::ZERO, DVec2::ONE).titled("T");
        for p in [DVec2::ZERO, DVec2::ONE, DVec2::new(0.0, 1.0)] {
            list.point(p, 3.0, Color::BLUE);
        }
        let shapes = [Marker::Disc, Marker::Square, Marker::Ring, Marker::Cross];
        for (i, m) in shapes.iter().enumerate() {
            list.legend.push(crate::display_list::LegendEntry {
                text: format!("{}. step number {}", i + 1, i + 1),
                color: Color::ROSE,
                marker: *m,
            });
        }
        let f = Frame::build(&list, &RenderOptions::new(240, 240));
        let discs: Vec<(DVec2, Marker)> = f
            .prims
            .iter()
            .filter_map(|p| match p {
                Prim::Disc { centre, marker, .. } => Some((*centre, *marker)),
                _ => None,
            })
            .collect();
        assert_eq!(discs.len(), 7);
        let (pts, keys) = discs.split_at(3);
        assert_eq!(keys.iter().map(|k| k.1).collect::<Vec<_>>(), shapes);
        let lowest_key = keys.iter().map(|k| k.0.y).fold(f64::MIN, f64::max);
        let highest_point = pts.iter().map(|p| p.0.y).fold(f64::MAX, f64::min);
        assert!(lowest_key + 8.0 < highest_point, "{keys:?} {pts:?}");
        // 240 px do not hold four entries in one row.
        assert!(keys[3].0.y > keys[0].0.y, "{keys:?}");
        for (t, b) in label_boxes(&f).iter().filter(|(t, _)| t.contains("step")) {
            assert!(b[0] >= 0.0 && b[2] <= 240.0, "{t} {b:?}");
        }
    }

    #[test]
    fn plane_view_keeps_aspect_and_centres() {
        let mut list = DisplayList::plane(DVec2::ZERO, DVec2::new(2.0, 1.0));
        list.point(DVec2::new(0.0, 0.0), 2.0, Color::BLUE);
        list.point(DVec2::new(2.0, 1.0), 2.0, Color::BLUE);
        let f = Frame::build(&list, &RenderOptions::new(216, 216));
        let c: Vec<DVec2> = f
            .prims
            .iter()
            .map(|p| match p {
                Prim::Disc { centre, .. } => *centre,
                _ => unreachable!(),
            })
            .collect();
        // Area 200×200 at (8, 8): scale 100 px/unit, the 2×1 box centred vertically.
        assert!((c[0] - DVec2::new(8.0, 158.0)).length() < 1e-9, "{}", c[0]);
        assert!((c[1] - DVec2::new(208.0, 58.0)).length() < 1e-9, "{}", c[1]);
    }

    #[test]
    fn triangles_lines_and_points_are_sorted_far_to_near_in_3d() {
        let cam = Camera::orbit(DVec3::ZERO, 10.0, 0.0, 0.0, 40.0); // eye on +x
        let mut list = DisplayList::with_camera(cam);
        let tri = |x: f64| {
            vec![
                DVec3::new(x, -1.0, -1.0),
                DVec3::new(x, 1.0, -1.0),
                DVec3::new(x, 0.0, 1.0),
            ]
        };
        list.polyline(&[DVec3::ZERO, DVec3::Z], 1.0, Color::BLACK);
        list.mesh(tri(2.0), vec![[0, 1, 2]], Color::ROSE, Shading::Flat); // near
        list.mesh(tri(-2.0), vec![[0, 1, 2]], Color::BLUE, Shading::Flat); // far
        let f = Frame::build(&list, &RenderOptions::new(100, 100));
        let kinds: Vec<String> = f
            .prims
            .iter()
            .map(|p| match p {
                Prim::Triangle { color, .. } => color.hex(),
                Prim::Polyline { .. } => "line".into(),
                _ => "other".into(),
            })
            .collect();
        assert_eq!(kinds, [Color::BLUE.hex(), "line".into(), Color::ROSE.hex()]);
    }

    #[test]
    fn polylines_are_cut_behind_the_camera_and_bad_indices_skipped() {
        let cam = Camera::orbit(DVec3::ZERO, 5.0, 0.0, 0.0, 40.0); // eye at (5, 0, 0)
        let mut list = DisplayList::with_camera(cam);
        let pts = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(10.0, 1.0, 0.0), // behind the eye
            DVec3::new(0.0, 2.0, 0.0),
            DVec3::new(0.0, 3.0, 0.0),
        ];
        list.polyline(&pts, 1.0, Color::BLACK);
        list.mesh(
            vec![DVec3::ZERO],
            vec![[0, 1, 2]],
            Color::ROSE,
            Shading::Flat,
        );
        list.point(DVec3::new(f64::NAN, 0.0, 0.0), 3.0, Color::BLUE);
        let f = Frame::build(&list, &RenderOptions::new(100, 100));
        let runs: Vec<usize> = f
            .prims
            .iter()
            .map(|p| match p {
                Prim::Polyline { points, .. } => points.len(),
                _ => panic!("unexpected {p:?}"),
            })
            .collect();
        assert_eq!(runs, [2, 2]);
    }

    #[test]
    fn zebra_and_isophote_shading_follow_their_formulas() {
        let cam = Camera::orbit(DVec3::ZERO, 5.0, 0.0, 0.0, 40.0);
        let proj = CameraProjector::new(&cam, DVec2::ZERO, DVec2::splat(100.0));
        let z = Shading::Zebra { stripes: 4 };
        // Facing the viewer: r = v, φ = 0, stripe 0 (light).
        let facing = shade(z, Color::ROSE, DVec3::Z, Some(&proj));
        assert!(facing.r > 130 && facing.r == facing.g, "{facing:?}");
        // n = (0, sin θ, cos θ): r = (0, sin 2θ, cos 2θ), φ = 2θ. θ = 15°: φ = 30°, stripe
        // ⌊4/6⌋ = 0 (light); θ = 30°: stripe ⌊4/3⌋ = 1 (dark); θ = 50°: stripe ⌊20/9⌋ = 2.
        let tilt = |deg: f64| {
            let t = deg.to_radians();
            DVec3::new(0.0, t.sin(), t.cos())
        };
        assert!(shade(z, Color::ROSE, tilt(15.0), Some(&proj)).r > 130);
        assert_eq!(shade(z, Color::ROSE, tilt(30.0), Some(&proj)).r, 25);
        assert!(shade(z, Color::ROSE, tilt(50.0), Some(&proj)).r > 130);
        assert_eq!(shade(z, Color::ROSE, tilt(-15.0), Some(&proj)).r, 25);
        // Isophotes: band ⌊bands·|n·l|⌋; even bands Lambert, odd bands darker.
        let l = proj.light();
        let iso = Shading::Isophote { bands: 10 };
        let n_even = l; // |n·l| = 1 → band 10 (even)
        let lit = shade(iso, Color::WHITE, n_even, Some(&proj));
        assert_eq!(lit, Color::WHITE.scaled(proj.lambert_normal(n_even)));
        // |n·l| = 0.35 → band 3 (odd).
        let odd = l * 0.35 + l.any_orthonormal_vector() * (1.0 - 0.35f64 * 0.35).sqrt();
        let dark = shade(iso, Color::WHITE, odd, Some(&proj));
        assert_eq!(dark, Color::WHITE.scaled(0.45 * proj.lambert_normal(odd)));
        // A 2D view has no light: every shading is flat.
        assert_eq!(shade(z, Color::ROSE, DVec3::Z, None), Color::ROSE);
    }
}
