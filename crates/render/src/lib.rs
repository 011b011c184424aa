//! Blossom's pictures without a window: the display list and its CPU back ends.
//!
//! A picture is a [`DisplayList`]: polylines with widths and colours, points, labels and
//! shaded triangle meshes in world coordinates, seen through a 2-D [`View::Plane`] or a 3-D
//! [`Camera`]. The same list is drawn by every back end — the tiny-skia raster here
//! ([`render`]), the SVG writer here ([`to_svg`]), and the editor's egui painter and wgpu
//! renderer in `blossom-app` — so a picture that is tested is the picture that is shown.
//! This crate depends on the `blossom` mathematics and on the drawing crates only (tiny-skia,
//! ab_glyph), never on a GUI toolkit: code that guards its own geometry with picture tests
//! depends on it alone.
//!
//! * [`display_list`]: what to draw, and helpers that draw Bézier curves and nets into it.
//! * [`camera`]: the orbit camera and its perspective [`CameraProjector`](camera::CameraProjector).
//! * [`frame`]: the projected, depth-sorted primitives that the back ends share.
//! * [`raster`]: tiny-skia, antialiased, byte-for-byte deterministic ([`render`]).
//! * [`svg`]: SVG from the same projected frame ([`to_svg`]).
//! * [`text`]: labels with the font shipped in `fonts/` (no system font is consulted).
//! * [`side_by_side`]: several views in one picture under one title and one caption.
//! * [`compare`]: image comparison that absorbs scattered antialiasing noise but rejects any
//!   connected cluster of changed pixels, with diff images and golden files
//!   ([`check_golden`]; `UPDATE_SNAPSHOTS` writes the missing or differing ones, never in CI).
//! * [`snapshot`]: the display list written as stable text (items, labels, coordinates rounded
//!   to a stated precision), compared exactly with a readable line diff
//!   ([`check_snapshot`]): robust across CPUs, and it catches every label and geometry change.
//!
//! ```
//! use blossom::curve::BezierCurve;
//! use blossom::glam::DVec2;
//! use blossom_render::{Color, DisplayList, RenderOptions, render, snapshot};
//!
//! let curve = BezierCurve::new(vec![DVec2::ZERO, DVec2::new(0.5, 1.0), DVec2::X]).unwrap();
//! let mut list = DisplayList::plane(DVec2::ZERO, DVec2::ONE).titled("A parabola");
//! list.bezier_curve(&curve, 2.5, Color::ROSE).control_polygon(curve.points());
//! let image = render(&list, &RenderOptions::new(240, 160)).unwrap();
//! assert_eq!((image.width(), image.height()), (240, 160));
//!
//! // The same list as text: every item, label and coordinate (to 1e-6 of the view).
//! let text = snapshot::to_text(&list);
//! assert!(text.contains("title \"A parabola\""));
//! ```

pub mod animation;
pub mod camera;
pub mod compare;
pub mod display_list;
pub mod frame;
pub mod image;
pub mod raster;
pub mod side_by_side;
pub mod snapshot;
pub mod svg;
pub mod text;

pub use blossom;
pub use camera::Camera;
pub use compare::{
    Comparison, GoldenError, GoldenOutcome, Tolerance, UpdateMode, UpdateReason, UpdateRefused,
    check_golden, check_golden_in, compare as compare_images, update_mode,
};
pub use display_list::{Color, DisplayList, Item, LabelPlacement, Marker, Shading, ToWorld, View};
pub use frame::RenderOptions;
pub use image::RgbaImage;
pub use raster::{RenderError, render};
pub use side_by_side::SideBySide;
pub use snapshot::{SnapshotOutcome, check_snapshot, check_text};
pub use svg::to_svg;
