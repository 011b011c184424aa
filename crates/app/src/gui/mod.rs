//! The editor window (eframe 0.37, wgpu renderer).
//!
//! First version: a cubic Bézier curve whose control points can be dragged.

use blossom::curve::BezierCurve;
use blossom::glam::DVec2;
use eframe::egui;
use std::path::PathBuf;

/// How the editor starts.
#[derive(Debug, Clone, Default)]
pub struct EditorOptions {
    /// A scene to open instead of the built-in example.
    pub open: Option<PathBuf>,
    /// Close after this many frames (smoke tests); also read from `BLOSSOM_SMOKE_FRAMES`.
    pub smoke_frames: Option<u64>,
}

/// Self-closing runs for CI and screenshots.
///
/// `BLOSSOM_SMOKE_FRAMES=N` (or `--smoke-frames N`) renders N frames, prints
/// `smoke run: rendered N frames on <adapter>` on stderr and closes the window.
/// `BLOSSOM_SCREENSHOT=out.png` additionally saves a screenshot of the last frame (egui's
/// `ViewportCommand::Screenshot`) and closes once it is written.
#[derive(Debug)]
pub struct SmokeControl {
    frames: Option<u64>,
    screenshot: Option<PathBuf>,
    frame: u64,
    requested: bool,
    done: std::sync::Arc<std::sync::atomic::AtomicBool>,
}

impl SmokeControl {
    /// From the options and the environment.
    pub fn from_env(frames: Option<u64>) -> Self {
        let frames = frames.or_else(|| {
            std::env::var("BLOSSOM_SMOKE_FRAMES")
                .ok()
                .and_then(|s| s.trim().parse().ok())
        });
        let screenshot = std::env::var_os("BLOSSOM_SCREENSHOT").map(PathBuf::from);
        let frames = frames.or(screenshot.as_ref().map(|_| 20));
        SmokeControl {
            frames,
            screenshot,
            frame: 0,
            requested: false,
            done: Default::default(),
        }
    }

    /// Call once per frame.
    pub fn tick(&mut self, ctx: &egui::Context, frame: &eframe::Frame) {
        use std::sync::atomic::Ordering;
        let Some(n) = self.frames else { return };
        self.frame += 1;
        ctx.request_repaint();
        if self.frame < n {
            return;
        }
        let adapter = frame
            .wgpu_render_state()
            .map(|rs| {
                let info = rs.adapter.get_info();
                format!("{} ({:?})", info.name, info.backend)
            })
            .unwrap_or_else(|| "no wgpu adapter".into());
        match &self.screenshot {
            Some(path) if !self.requested => {
                self.requested = true;
                let path = path.clone();
                let done = self.done.clone();
                ctx.request_screenshot(move |image| {
                    let size = image.size;
                    let bytes: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
                    let saved = tiny_skia::IntSize::from_wh(size[0] as u32, size[1] as u32)
                        .and_then(|s| tiny_skia::Pixmap::from_vec(bytes, s))
                        .map(|p| p.save_png(&path));
                    match saved {
                        Some(Ok(())) => {
                            eprintln!("smoke run: screenshot saved to {}", path.display())
                        }
                        _ => eprintln!(
                            "smoke run: could not save the screenshot to {}",
                            path.display()
                        ),
                    }
                    done.store(true, Ordering::SeqCst);
                });
            }
            Some(_) if !self.done.load(Ordering::SeqCst) && self.frame < n + 120 => {}
            _ => {
                eprintln!("smoke run: rendered {} frames on {adapter}", self.frame);
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                self.frames = None;
            }
        }
    }
}

/// Opens the editor window and runs until it is closed.
pub fn run_editor(opts: EditorOptions) -> Result<(), eframe::Error> {
    let smoke = SmokeControl::from_env(opts.smoke_frames);
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_title("Blossom"),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    eframe::run_native(
        "Blossom",
        native,
        Box::new(move |_cc| Ok(Box::new(EditorApp::new(smoke)))),
    )
}

/// The editor's state.
#[derive(Debug)]
pub struct EditorApp {
    /// Control points of the example curve, in the unit square.
    pub points: Vec<DVec2>,
    dragging: Option<usize>,
    smoke: SmokeControl,
}

impl EditorApp {
    /// The built-in example: one cubic curve.
    pub fn new(smoke: SmokeControl) -> Self {
        EditorApp {
            points: vec![
                DVec2::new(0.1, 0.2),
                DVec2::new(0.3, 0.9),
                DVec2::new(0.7, 0.1),
                DVec2::new(0.9, 0.8),
            ],
            dragging: None,
            smoke,
        }
    }
}

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.smoke.tick(ui.ctx(), frame);
        egui::CentralPanel::default().show(ui, |ui| {
            ui.heading("Blossom — cubic Bézier curve (drag the control points)");
            let (resp, painter) = ui.allocate_painter(ui.available_size(), egui::Sense::drag());
            let rect = resp.rect;
            let to_screen = |p: DVec2| {
                egui::pos2(
                    rect.left() + p.x as f32 * rect.width(),
                    rect.bottom() - p.y as f32 * rect.height(),
                )
            };
            let from_screen = |q: egui::Pos2| {
                DVec2::new(
                    ((q.x - rect.left()) / rect.width()) as f64,
                    ((rect.bottom() - q.y) / rect.height()) as f64,
                )
            };
            if resp.drag_started()
                && let Some(pos) = resp.interact_pointer_pos()
            {
                self.dragging = self
                    .points
                    .iter()
                    .position(|&p| to_screen(p).distance(pos) < 12.0);
            }
            if resp.dragged()
                && let (Some(i), Some(pos)) = (self.dragging, resp.interact_pointer_pos())
            {
                self.points[i] = from_screen(pos).clamp(DVec2::ZERO, DVec2::ONE);
            }
            if resp.drag_stopped() {
                self.dragging = None;
            }
            let curve = BezierCurve::from_points_unchecked(self.points.clone());
            let poly: Vec<egui::Pos2> = (0..=200)
                .map(|k| to_screen(curve.eval(k as f64 / 200.0)))
                .collect();
            let net: Vec<egui::Pos2> = self.points.iter().map(|&p| to_screen(p)).collect();
            painter.add(egui::Shape::line(
                net.clone(),
                egui::Stroke::new(1.0, egui::Color32::GRAY),
            ));
            painter.add(egui::Shape::line(
                poly,
                egui::Stroke::new(2.5, egui::Color32::from_rgb(220, 80, 120)),
            ));
            for p in net {
                painter.circle_filled(p, 6.0, egui::Color32::from_rgb(60, 120, 220));
            }
        });
    }
}
