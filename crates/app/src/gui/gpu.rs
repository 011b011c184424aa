//! The wgpu back end of the display list: meshes and solid lines of a 3D list drawn through
//! eframe's paint callback ([`egui_wgpu::CallbackTrait`]) with a depth buffer, per-pixel
//! shading, and the painter for what stays 2D (points, labels, dashed lines) on top.
//!
//! * The CPU prepares one vertex stream per view and frame (a few thousand triangles for the
//!   editor's scenes): clip coordinates from the same [`CameraProjector`] as the raster back end
//!   (x_ndc = s·x_cam/(d·w/2), y_ndc = s·y_cam/(d·h/2), z/w = f(d − n)/((f − n)d), w = d, with
//!   d the depth, s the pixel scale and [n, f] the scene's depth range), the normal in camera
//!   coordinates, the base colour and the shading ([`Shading`]).
//! * The fragment shader normalises the interpolated normal and evaluates the same formulas
//!   as [`blossom_render::frame::shade`] — Lambert, zebra stripes, isophotes — per pixel (the
//!   tiny-skia raster evaluates them per triangle).
//! * Solid polylines become screen-space quads of their pixel width, depth-tested with the
//!   bias of [`blossom_render::frame::DEPTH_BIAS`] so that lines lying on a surface stay visible.
//! * Cost: each mesh vertex is transformed once (not once per triangle using it), then the
//!   triangles copy their vertices' records; and the stream of a view is kept (in egui's
//!   memory, per view) with a fingerprint of what it depends on — the meshes and solid lines of
//!   the list, the list's bounds, the projector, the viewport size and the target's encoding —
//!   so that a frame where none of them changed (idle, a hover, a label) reuses it instead of
//!   rebuilding it ([`paint`]). No CPU depth sort or shading is done for what the GPU draws.
//!
//! The pipeline is created once from the window's render state ([`init`]); without one (the
//! kittest tests, a GL or software fallback without wgpu) the widget paints everything with
//! egui's painter. The window asks for a 32-bit depth buffer and 4× MSAA ([`DEPTH_FORMAT`],
//! [`MSAA`]) so the pipeline matches egui's render pass.

use blossom::glam::{DVec2, DVec3};
use blossom_render::camera::CameraProjector;
use blossom_render::display_list::{Color, DisplayList, Item, Shading};
use blossom_render::frame::DEPTH_BIAS;
use eframe::egui;
use eframe::egui_wgpu::{self, wgpu};
use std::sync::Arc;

/// Depth buffer bits asked of eframe (`NativeOptions::depth_buffer`).
pub const DEPTH_BITS: u8 = 32;
/// The depth format egui-wgpu creates for [`DEPTH_BITS`].
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Multisampling asked of eframe (`NativeOptions::multisampling`).
pub const MSAA: u16 = 4;

/// One vertex: clip position, camera-space normal, straight-alpha sRGB colour, and
/// (mode, parameter, ambient, sRGB target) where mode 0 = flat, 1 = Lambert, 2 = zebra,
/// 3 = isophote; then the light direction in camera coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C)]
pub struct GpuVertex {
    /// Clip-space position.
    pub clip: [f32; 4],
    /// Normal in camera coordinates (not necessarily unit).
    pub normal: [f32; 4],
    /// Colour, 0–1 per channel, sRGB-encoded, straight alpha.
    pub color: [f32; 4],
    /// Mode, stripes/bands, ambient, target-is-sRGB flag.
    pub params: [f32; 4],
    /// Light direction (camera coordinates, unit).
    pub light: [f32; 4],
}

const VERTEX_FLOATS: usize = 20;

const SHADER: &str = r#"
struct V {
    @location(0) clip: vec4<f32>,
    @location(1) normal: vec4<f32>,
    @location(2) color: vec4<f32>,
    @location(3) params: vec4<f32>,
    @location(4) light: vec4<f32>,
};
struct F {
    @builtin(position) pos: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) color: vec4<f32>,
    @location(2) params: vec4<f32>,
    @location(3) light: vec3<f32>,
};
@vertex fn vs(v: V) -> F {
    var o: F;
    o.pos = v.clip;
    o.normal = v.normal.xyz;
    o.color = v.color;
    o.params = v.params;
    o.light = v.light.xyz;
    return o;
}
fn to_linear(c: vec3<f32>) -> vec3<f32> {
    let lo = c / 12.92;
    let hi = pow((c + 0.055) / 1.055, vec3<f32>(2.4));
    return select(hi, lo, c <= vec3<f32>(0.04045));
}
@fragment fn fs(f: F) -> @location(0) vec4<f32> {
    let mode = i32(f.params.x + 0.5);
    var rgb = f.color.rgb;
    if (mode != 0) {
        var n = f.normal;
        let len = length(n);
        if (len > 0.0) { n = n / len; }
        let ambient = f.params.z;
        let lambert = ambient + (1.0 - ambient) * min(abs(dot(n, f.light)), 1.0);
        if (mode == 1) {
            rgb = rgb * lambert;
        } else if (mode == 2) {
            // Reflected view direction r = 2(n·v)n − v, v = (0, 0, 1); stripes of its angle.
            let r = n * (2.0 * n.z) - vec3<f32>(0.0, 0.0, 1.0);
            let phi = atan2(r.y, r.z);
            let k = i32(floor(f.params.y * phi / 3.14159265));
            if ((k % 2 + 2) % 2 == 0) {
                rgb = vec3<f32>(245.0 / 255.0) * (0.55 + 0.45 * lambert);
            } else {
                rgb = vec3<f32>(25.0 / 255.0, 25.0 / 255.0, 30.0 / 255.0);
            }
        } else {
            let c = abs(dot(n, f.light));
            let k = i32(floor(f.params.y * c));
            if (k % 2 == 0) { rgb = rgb * lambert; } else { rgb = rgb * 0.45 * lambert; }
        }
    }
    if (f.params.w > 0.5) { rgb = to_linear(rgb); }
    let a = f.color.a;
    return vec4<f32>(rgb * a, a);
}
"#;

/// The GPU resources shared by every view (kept in egui-wgpu's callback resources).
struct GpuResources {
    pipeline: wgpu::RenderPipeline,
    buffers: std::collections::HashMap<u64, (wgpu::Buffer, u64)>,
}

/// Whether the GPU path is ready (set once by [`init`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GpuAvailable {
    /// The render target is sRGB (colours are converted in the shader).
    pub srgb: bool,
}

/// Creates the pipeline for the window's render state; `None` when there is no wgpu state.
pub fn init(rs: Option<&egui_wgpu::RenderState>) -> Option<GpuAvailable> {
    init_with_samples(rs, MSAA.max(1) as u32)
}

/// [`init`] for a render pass with `samples` samples per pixel (the web canvas has 1).
pub fn init_with_samples(
    rs: Option<&egui_wgpu::RenderState>,
    samples: u32,
) -> Option<GpuAvailable> {
    let rs = rs?;
    let device = &rs.device;
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("blossom_mesh"),
        source: wgpu::ShaderSource::Wgsl(SHADER.into()),
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("blossom_mesh"),
        bind_group_layouts: &[],
        immediate_size: 0,
    });
    let attributes: Vec<wgpu::VertexAttribute> = (0..5)
        .map(|i| wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Float32x4,
            offset: 16 * i as u64,
            shader_location: i,
        })
        .collect();
    let srgb = rs.target_format.is_srgb();
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("blossom_mesh"),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: (VERTEX_FLOATS * 4) as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &attributes,
            })],
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::LessEqual),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: samples,
            ..Default::default()
        },
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: rs.target_format,
                blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    });
    rs.renderer.write().callback_resources.insert(GpuResources {
        pipeline,
        buffers: Default::default(),
    });
    Some(GpuAvailable { srgb })
}

/// The paint callback of one view: its vertices for this frame.
struct MeshCallback {
    key: u64,
    vertices: Arc<Vec<f32>>,
}

impl egui_wgpu::CallbackTrait for MeshCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(res) = resources.get_mut::<GpuResources>() else {
            return Vec::new();
        };
        let mut bytes: Vec<u8> = Vec::with_capacity(self.vertices.len() * 4);
        for f in self.vertices.iter() {
            bytes.extend_from_slice(&f.to_ne_bytes());
        }
        let need = (bytes.len() as u64).max(16);
        let entry = res.buffers.entry(self.key);
        let (buf, cap) = entry.or_insert_with(|| {
            (
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("blossom_mesh_vertices"),
                    size: need.next_power_of_two(),
                    usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                }),
                need.next_power_of_two(),
            )
        });
        if *cap < need {
            *cap = need.next_power_of_two();
            *buf = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("blossom_mesh_vertices"),
                size: *cap,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
        }
        if !bytes.is_empty() {
            queue.write_buffer(buf, 0, &bytes);
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(res) = resources.get::<GpuResources>() else {
            return;
        };
        let Some((buf, _)) = res.buffers.get(&self.key) else {
            return;
        };
        let n = (self.vertices.len() / VERTEX_FLOATS) as u32;
        if n == 0 {
            return;
        }
        render_pass.set_pipeline(&res.pipeline);
        render_pass.set_vertex_buffer(0, buf.slice(..));
        render_pass.draw(0..n, 0..1);
    }
}

/// Clip coordinates of camera point `c` for a viewport of `size` pixels, depth range [n, f].
fn clip_of(proj: &CameraProjector, c: DVec3, size: DVec2, n: f64, f: f64) -> [f32; 4] {
    let d = -c.z;
    let s = proj.scale();
    [
        (c.x * s / (0.5 * size.x)) as f32,
        (c.y * s / (0.5 * size.y)) as f32,
        (f * (d - n) / (f - n)) as f32,
        d as f32,
    ]
}

/// The vertex stream of the meshes and solid polylines of `list` seen by `proj` in a
/// viewport of `size` pixels (see the module documentation). `srgb`: the target converts.
pub fn vertices(list: &DisplayList, proj: &CameraProjector, size: DVec2, srgb: bool) -> Vec<f32> {
    let mut out = Vec::new();
    vertices_into(list, proj, size, srgb, &mut out);
    out
}

/// [`vertices`] into `out` (cleared first; its capacity is reused): the depth range of
/// everything drawn (`depth_range`), then each mesh and solid polyline in list order
/// (`mesh`, `polyline`).
pub fn vertices_into(
    list: &DisplayList,
    proj: &CameraProjector,
    size: DVec2,
    srgb: bool,
    out: &mut Vec<f32>,
) {
    out.clear();
    let Some((near, far)) = depth_range(list, proj) else {
        return;
    };
    let light = proj.light();
    let stream = Stream {
        proj,
        size,
        near,
        far,
        bias: list
            .bounds()
            .map_or(0.0, |(lo, hi)| DEPTH_BIAS * (hi - lo).length()),
        light4: [light.x as f32, light.y as f32, light.z as f32, 0.0],
        ambient: proj.ambient() as f32,
        srgb_flag: if srgb { 1.0 } else { 0.0 },
    };
    let mut per_vertex = Vec::new();
    for item in &list.items {
        match item {
            Item::Mesh { .. } => stream.mesh(out, &mut per_vertex, item),
            Item::Polyline {
                points,
                width,
                color,
                closed,
                dashed: false,
            } => stream.polyline(out, points, *width, *color, *closed),
            _ => {}
        }
    }
}

/// The depth range [near, far] of the clip space: around the camera depths of every mesh
/// vertex and polyline point of `list` (`None` when nothing lies in front of the camera).
fn depth_range(list: &DisplayList, proj: &CameraProjector) -> Option<(f64, f64)> {
    let mut dmin = f64::INFINITY;
    let mut dmax: f64 = 0.0;
    let mut see = |p: &DVec3| {
        let d = -proj.to_camera(*p).z;
        if d.is_finite() && d > 0.0 {
            dmin = dmin.min(d);
            dmax = dmax.max(d);
        }
    };
    for item in &list.items {
        match item {
            Item::Mesh { positions, .. } => positions.iter().for_each(&mut see),
            Item::Polyline { points, .. } => points.iter().for_each(&mut see),
            _ => {}
        }
    }
    if !dmin.is_finite() || dmax <= 0.0 {
        return None;
    }
    Some(((dmin * 0.5).max(dmax * 1e-4), dmax * 1.5 + 1e-9))
}

/// What every vertex of one stream shares: the projection, the viewport, the depth range,
/// the polylines' depth bias, the light and the target's colour space.
struct Stream<'a> {
    proj: &'a CameraProjector,
    size: DVec2,
    near: f64,
    far: f64,
    bias: f64,
    light4: [f32; 4],
    ambient: f32,
    srgb_flag: f32,
}

impl Stream<'_> {
    /// Appends one vertex: clip position, camera normal, colour, shading parameters, light.
    fn push(
        &self,
        out: &mut Vec<f32>,
        clip: [f32; 4],
        normal: [f32; 4],
        color: [f32; 4],
        params: [f32; 4],
    ) {
        out.extend_from_slice(&clip);
        out.extend_from_slice(&normal);
        out.extend_from_slice(&color);
        out.extend_from_slice(&params);
        out.extend_from_slice(&self.light4);
    }

    /// A direction in camera coordinates, as a vertex normal.
    fn normal4(&self, n: DVec3) -> [f32; 4] {
        let c = self.proj.normal_to_camera(n);
        [c.x as f32, c.y as f32, c.z as f32, 0.0]
    }

    /// The triangles of a mesh item with its shading: three vertices each, with the mesh's
    /// normals where it has one per position, else the face normal; triangles with a
    /// vertex that is not finite are left out. `per_vertex`: scratch space.
    fn mesh(
        &self,
        out: &mut Vec<f32>,
        per_vertex: &mut Vec<Option<([f32; 4], [f32; 4])>>,
        item: &Item,
    ) {
        let Item::Mesh {
            positions,
            normals,
            triangles,
            color,
            shading,
        } = item
        else {
            return;
        };
        let (mode, param) = match shading {
            Shading::Flat => (0.0, 0.0),
            Shading::Lambert => (1.0, 0.0),
            Shading::Zebra { stripes } => (2.0, *stripes.max(&1) as f32),
            Shading::Isophote { bands } => (3.0, *bands.max(&1) as f32),
        };
        let params = [mode, param, self.ambient, self.srgb_flag];
        let col = [
            color.r as f32 / 255.0,
            color.g as f32 / 255.0,
            color.b as f32 / 255.0,
            color.a as f32 / 255.0,
        ];
        let normals = normals.as_ref().filter(|n| n.len() == positions.len());
        per_vertex.clear();
        per_vertex.extend(positions.iter().enumerate().map(|(i, p)| {
            p.is_finite().then(|| {
                let clip = clip_of(
                    self.proj,
                    self.proj.to_camera(*p),
                    self.size,
                    self.near,
                    self.far,
                );
                (clip, normals.map_or([0.0; 4], |ns| self.normal4(ns[i])))
            })
        }));
        out.reserve(triangles.len() * 3 * VERTEX_FLOATS);
        for t in triangles {
            let v = t.map(|i| per_vertex.get(i as usize).copied().flatten());
            let [Some(a), Some(b), Some(c)] = v else {
                continue;
            };
            if normals.is_some() {
                for (clip, n) in [a, b, c] {
                    self.push(out, clip, n, col, params);
                }
            } else {
                let p = t.map(|i| positions[i as usize]);
                let face = self.normal4((p[1] - p[0]).cross(p[2] - p[0]));
                for (clip, _) in [a, b, c] {
                    self.push(out, clip, face, col, params);
                }
            }
        }
    }

    /// A solid polyline as screen-space quads (two triangles per segment), each extended by
    /// half a width at both ends (square caps close the joins) and drawn `bias` nearer than
    /// its depth; thin lines keep their coverage as alpha.
    fn polyline(
        &self,
        out: &mut Vec<f32>,
        points: &[DVec3],
        width: f32,
        color: Color,
        closed: bool,
    ) {
        let (proj, size, near, far) = (self.proj, self.size, self.near, self.far);
        let a = color.a as f32 / 255.0 * width.clamp(0.0, 1.0).max(0.35);
        let col = [
            color.r as f32 / 255.0,
            color.g as f32 / 255.0,
            color.b as f32 / 255.0,
            a,
        ];
        let params = [0.0, 0.0, self.ambient, self.srgb_flag];
        let z4 = [0.0, 0.0, 1.0, 0.0];
        let half = (width.max(1.0) * 0.5) as f64;
        let n = points.len();
        let pairs = if closed && n > 2 {
            n
        } else {
            n.saturating_sub(1)
        };
        let ndc = |p: DVec2, d: f64| {
            let q = p - proj.centre();
            let d = (d - self.bias).max(near);
            [
                (q.x / (0.5 * size.x)) as f32,
                (-q.y / (0.5 * size.y)) as f32,
                (far * (d - near) / ((far - near) * d)) as f32,
                1.0,
            ]
        };
        for i in 0..pairs {
            let (Some((pa, da)), Some((pb, db))) =
                (proj.project(points[i]), proj.project(points[(i + 1) % n]))
            else {
                continue;
            };
            let dir = (pb - pa).try_normalize().unwrap_or(DVec2::X);
            let (pa, pb) = (pa - dir * half, pb + dir * half);
            let perp = DVec2::new(-dir.y, dir.x) * half;
            let corners = [
                ndc(pa + perp, da),
                ndc(pa - perp, da),
                ndc(pb + perp, db),
                ndc(pb - perp, db),
            ];
            for k in [0, 1, 2, 2, 1, 3] {
                self.push(out, corners[k], z4, col, params);
            }
        }
    }
}

/// A fingerprint of everything [`vertices`] reads: the meshes and solid polylines of `list`,
/// its bounds (the line depth bias), the projector, the viewport size and `srgb` (FNV-1a-style
/// mixing of the bit patterns; a collision only reuses a stale stream for a frame, the next
/// change rebuilds it).
pub fn fingerprint(list: &DisplayList, proj: &CameraProjector, size: DVec2, srgb: bool) -> u64 {
    let mut h = Fx(0xcbf2_9ce4_8422_2325);
    let v3 = |h: &mut Fx, p: &DVec3| {
        h.add(p.x.to_bits());
        h.add(p.y.to_bits());
        h.add(p.z.to_bits());
    };
    h.add(u64::from(srgb));
    h.add(size.x.to_bits());
    h.add(size.y.to_bits());
    for b in format!("{proj:?}").bytes() {
        h.add(u64::from(b));
    }
    if let Some((lo, hi)) = list.bounds() {
        v3(&mut h, &lo);
        v3(&mut h, &hi);
    }
    for item in &list.items {
        match item {
            Item::Mesh {
                positions,
                normals,
                triangles,
                color,
                shading,
            } => {
                h.add(1);
                h.add(positions.len() as u64);
                positions.iter().for_each(|p| v3(&mut h, p));
                if let Some(ns) = normals {
                    h.add(ns.len() as u64);
                    ns.iter().for_each(|p| v3(&mut h, p));
                }
                h.add(triangles.len() as u64);
                for t in triangles {
                    h.add(u64::from(t[0]) | u64::from(t[1]) << 21 | u64::from(t[2]) << 42);
                }
                h.add(u64::from(u32::from_ne_bytes([
                    color.r, color.g, color.b, color.a,
                ])));
                let (mode, param) = match shading {
                    Shading::Flat => (0, 0),
                    Shading::Lambert => (1, 0),
                    Shading::Zebra { stripes } => (2, *stripes as u64),
                    Shading::Isophote { bands } => (3, *bands as u64),
                };
                h.add(mode);
                h.add(param);
            }
            Item::Polyline {
                points,
                width,
                color,
                closed,
                dashed: false,
            } => {
                h.add(2);
                h.add(points.len() as u64);
                points.iter().for_each(|p| v3(&mut h, p));
                h.add(u64::from(width.to_bits()));
                h.add(u64::from(u32::from_ne_bytes([
                    color.r, color.g, color.b, color.a,
                ])));
                h.add(u64::from(*closed));
            }
            _ => {}
        }
    }
    h.0
}

/// Multiply-xor mixing of 64-bit words.
struct Fx(u64);

impl Fx {
    fn add(&mut self, x: u64) {
        self.0 = (self.0 ^ x)
            .wrapping_mul(0x0000_0100_0000_01b3)
            .rotate_left(5);
    }
}

/// A view's vertex stream kept across frames with its [`fingerprint`].
#[derive(Clone, Default)]
struct StreamCache {
    key: u64,
    vertices: Arc<Vec<f32>>,
    /// How many frames in a row reused the stream.
    hits: u64,
}

/// Adds the paint callback drawing `list`'s meshes and solid lines into `rect`; the vertex
/// stream is rebuilt only when its [`fingerprint`] changed since the last frame of this view
/// (`key`).
pub fn paint(
    painter: &egui::Painter,
    rect: egui::Rect,
    key: u64,
    list: &DisplayList,
    proj: &CameraProjector,
    gpu: GpuAvailable,
) {
    let vertices = stream(painter.ctx(), key, list, proj, rect, gpu);
    painter.add(egui_wgpu::Callback::new_paint_callback(
        rect,
        MeshCallback { key, vertices },
    ));
}

/// The vertex stream of view `key` for this frame: the kept one when nothing it depends on
/// changed, else a new one (kept for the next frame).
fn stream(
    ctx: &egui::Context,
    key: u64,
    list: &DisplayList,
    proj: &CameraProjector,
    rect: egui::Rect,
    gpu: GpuAvailable,
) -> Arc<Vec<f32>> {
    let size = DVec2::new(rect.width() as f64, rect.height() as f64);
    let print = fingerprint(list, proj, size, gpu.srgb);
    let id = egui::Id::unique(("blossom_gpu_stream", key));
    let mut kept: StreamCache = ctx.data_mut(|d| d.remove_temp(id)).unwrap_or_default();
    if kept.key == print && !kept.vertices.is_empty() {
        kept.hits += 1;
    } else {
        // Reuse the old allocation when no callback of an earlier frame still holds it.
        let mut buf = Arc::try_unwrap(std::mem::take(&mut kept.vertices)).unwrap_or_default();
        vertices_into(list, proj, size, gpu.srgb, &mut buf);
        kept = StreamCache {
            key: print,
            vertices: Arc::new(buf),
            hits: 0,
        };
    }
    let out = kept.vertices.clone();
    ctx.data_mut(|d| d.insert_temp(id, kept));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use blossom_render::camera::Camera;
    use blossom_render::display_list::Color;

    #[test]
    fn clip_coordinates_land_on_the_projected_pixels_and_order_depth() {
        let cam = Camera::orbit(DVec3::new(0.2, 0.1, 0.0), 4.0, 30.0, 25.0, 35.0);
        let size = DVec2::new(300.0, 200.0);
        let proj = CameraProjector::new(&cam, DVec2::ZERO, size);
        let tri = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.3),
            DVec3::new(0.0, 1.0, -0.2),
        ];
        let mut l = DisplayList::with_camera(cam);
        l.mesh(tri.clone(), vec![[0, 1, 2]], Color::ROSE, Shading::Lambert);
        let v = vertices(&l, &proj, size, false);
        assert_eq!(v.len(), 3 * VERTEX_FLOATS);
        let mut depths = Vec::new();
        for (k, p) in tri.iter().enumerate() {
            let c = &v[k * VERTEX_FLOATS..k * VERTEX_FLOATS + 4];
            let (x, y, z, w) = (c[0] as f64, c[1] as f64, c[2] as f64, c[3] as f64);
            let px = DVec2::new((1.0 + x / w) * 0.5 * size.x, (1.0 - y / w) * 0.5 * size.y);
            let (expect, d) = proj.project(*p).unwrap();
            assert!((px - expect).length() < 1e-3, "{px} vs {expect}");
            assert!((w - d).abs() < 1e-5);
            assert!((0.0..=1.0).contains(&(z / w)), "{}", z / w);
            depths.push((d, z / w));
        }
        // z/w grows with the depth.
        depths.sort_by(|a, b| a.0.total_cmp(&b.0));
        assert!(depths[0].1 < depths[1].1 && depths[1].1 < depths[2].1);
        // Mode 1 = Lambert, light and ambient passed through.
        assert_eq!(v[12], 1.0);
        assert!((v[14] - 0.3).abs() < 1e-6);
    }

    #[test]
    fn solid_lines_become_quads_dashed_lines_do_not() {
        let cam = Camera::orbit(DVec3::ZERO, 4.0, 0.0, 20.0, 35.0);
        let size = DVec2::new(200.0, 200.0);
        let proj = CameraProjector::new(&cam, DVec2::ZERO, size);
        let mut l = DisplayList::with_camera(cam);
        l.polyline(&[DVec3::ZERO, DVec3::Y, DVec3::Z], 2.0, Color::BLACK);
        l.dashed(&[DVec3::ZERO, DVec3::X], 1.0, Color::GREY);
        let v = vertices(&l, &proj, size, false);
        // Two segments, six vertices each.
        assert_eq!(v.len(), 12 * VERTEX_FLOATS);
    }

    /// Two triangles of a quad with vertex normals, one triangle with an index out of range
    /// and one touching a non-finite vertex.
    fn quad_list(cam: &Camera) -> DisplayList {
        let mut l = DisplayList::with_camera(*cam);
        let pos = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.1),
            DVec3::new(0.0, 1.0, 0.2),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(f64::NAN, 0.0, 0.0),
        ];
        let normals: Vec<DVec3> = (0..5)
            .map(|k| DVec3::new(0.1 * k as f64, 0.05, 1.0).normalize())
            .collect();
        l.push(Item::Mesh {
            positions: pos,
            normals: Some(normals),
            triangles: vec![[0, 1, 2], [2, 1, 3], [0, 1, 9], [0, 4, 3]],
            color: Color::ROSE,
            shading: Shading::Zebra { stripes: 6 },
        });
        l
    }

    #[test]
    fn mesh_vertices_carry_their_own_normals_and_bad_triangles_are_skipped() {
        let cam = Camera::orbit(DVec3::new(0.5, 0.5, 0.0), 4.0, 30.0, 25.0, 35.0);
        let size = DVec2::new(300.0, 200.0);
        let proj = CameraProjector::new(&cam, DVec2::ZERO, size);
        let l = quad_list(&cam);
        let v = vertices(&l, &proj, size, true);
        assert_eq!(v.len(), 6 * VERTEX_FLOATS, "two good triangles");
        let Item::Mesh {
            positions, normals, ..
        } = &l.items[0]
        else {
            unreachable!()
        };
        let ns = normals.as_ref().unwrap();
        for (k, &i) in [0usize, 1, 2, 2, 1, 3].iter().enumerate() {
            let r = &v[k * VERTEX_FLOATS..(k + 1) * VERTEX_FLOATS];
            let (px, _) = proj.project(positions[i]).unwrap();
            let (x, y, w) = (r[0] as f64, r[1] as f64, r[3] as f64);
            let got = DVec2::new((1.0 + x / w) * 0.5 * size.x, (1.0 - y / w) * 0.5 * size.y);
            assert!((got - px).length() < 1e-3, "vertex {k}: {got} vs {px}");
            let n = proj.normal_to_camera(ns[i]);
            assert!((r[4] as f64 - n.x).abs() < 1e-6 && (r[6] as f64 - n.z).abs() < 1e-6);
            // Zebra with 6 stripes, sRGB target.
            assert_eq!([r[12], r[13], r[15]], [2.0, 6.0, 1.0]);
        }
        // Without vertex normals every vertex of a triangle carries the face normal.
        let mut flat = l.clone();
        if let Item::Mesh { normals, .. } = &mut flat.items[0] {
            *normals = None;
        }
        let v = vertices(&flat, &proj, size, false);
        assert_eq!(v.len(), 6 * VERTEX_FLOATS);
        let face =
            proj.normal_to_camera((positions[1] - positions[0]).cross(positions[2] - positions[0]));
        for k in 0..3 {
            let r = &v[k * VERTEX_FLOATS..];
            assert!((r[4] as f64 - face.x).abs() < 1e-6 && (r[5] as f64 - face.y).abs() < 1e-6);
        }
    }

    #[test]
    fn the_stream_is_reused_until_the_list_or_the_view_changes() {
        let ctx = egui::Context::default();
        let cam = Camera::orbit(DVec3::new(0.5, 0.5, 0.0), 4.0, 30.0, 25.0, 35.0);
        let rect = egui::Rect::from_min_size(egui::pos2(10.0, 20.0), egui::vec2(300.0, 200.0));
        let size = DVec2::new(300.0, 200.0);
        let proj = CameraProjector::new(&cam, DVec2::ZERO, size);
        let gpu = GpuAvailable { srgb: true };
        // Finite vertices only (a NaN vertex would make the list's bounds depend on the
        // order of the items after it).
        let mut l = quad_list(&cam);
        if let Item::Mesh {
            positions,
            triangles,
            ..
        } = &mut l.items[0]
        {
            positions[4] = DVec3::new(0.5, 0.5, 0.0);
            triangles.truncate(2);
        }
        let a = stream(&ctx, 7, &l, &proj, rect, gpu);
        assert_eq!(*a, vertices(&l, &proj, size, true));
        let b = stream(&ctx, 7, &l, &proj, rect, gpu);
        assert!(Arc::ptr_eq(&a, &b), "unchanged: the kept stream");
        // A moved vertex, another camera, another size, another view key: rebuilt.
        let mut moved = l.clone();
        if let Item::Mesh { positions, .. } = &mut moved.items[0] {
            positions[3].z += 0.25;
        }
        let c = stream(&ctx, 7, &moved, &proj, rect, gpu);
        assert!(!Arc::ptr_eq(&b, &c));
        assert_eq!(*c, vertices(&moved, &proj, size, true));
        assert_ne!(*c, *b);
        let cam2 = Camera::orbit(DVec3::new(0.5, 0.5, 0.0), 4.0, 31.0, 25.0, 35.0);
        let proj2 = CameraProjector::new(&cam2, DVec2::ZERO, size);
        let d = stream(&ctx, 7, &moved, &proj2, rect, gpu);
        assert_eq!(*d, vertices(&moved, &proj2, size, true));
        let e = stream(&ctx, 8, &moved, &proj2, rect, gpu);
        assert!(!Arc::ptr_eq(&d, &e), "each view keeps its own stream");
        let f = stream(&ctx, 7, &moved, &proj2, rect, gpu);
        assert!(Arc::ptr_eq(&d, &f));
        // A label or a handle (drawn by the painter) does not touch the stream.
        let mut labelled = moved.clone();
        labelled.point(DVec3::new(0.5, 0.5, 0.1), 3.0, Color::BLACK);
        let g = stream(&ctx, 7, &labelled, &proj2, rect, gpu);
        assert!(Arc::ptr_eq(&f, &g));
    }
}
