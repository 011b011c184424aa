//! Headless rendering: the display list and its CPU back ends (issue 9).
//!
//! * [`display_list`]: what to draw — polylines with widths and colours, points, labels,
//!   shaded triangle meshes — in world coordinates, with a 2D [`View::Plane`] or a 3D
//!   [`Camera`]. The single source for the egui window, the raster and the SVG.
//! * [`raster`]: tiny-skia, antialiased, byte-for-byte deterministic ([`render`]).
//! * [`svg`]: SVG export from the same projected [`frame::Frame`] ([`to_svg`]).
//! * [`compare`]: image comparison with a tolerance and a diff image, and golden-image
//!   (screenshot) checks ([`check_golden`], `UPDATE_SNAPSHOTS=1`).
//! * [`side_by_side`]: several views in one picture under one title and one caption.
//! * [`text`]: labels with the font shipped in `assets/fonts/` (no system fonts).
//! * [`figures`]: construction figures of Farin's paper (de Casteljau schemes, Figs. 1, 5).
//! * [`teaching`]: Lasser's construction stages (Figs. 2a–2f) for the teaching view.
//! * [`triangles`]: triangulations — Bézier patches, C^r badges, Clough–Tocher splits.
//!
//! ```
//! use blossom::curve::BezierCurve;
//! use blossom::glam::DVec2;
//! use blossom_app::render::{Color, DisplayList, RenderOptions, render};
//!
//! let curve = BezierCurve::new(vec![DVec2::ZERO, DVec2::new(0.5, 1.0), DVec2::X]).unwrap();
//! let mut list = DisplayList::plane(DVec2::ZERO, DVec2::ONE).titled("A parabola");
//! list.bezier_curve(&curve, 2.5, Color::ROSE).control_polygon(curve.points());
//! let image = render(&list, &RenderOptions::new(240, 160)).unwrap();
//! assert_eq!((image.width(), image.height()), (240, 160));
//! ```

pub mod camera;
pub mod compare;
pub mod display_list;
pub mod figures;
pub mod frame;
pub mod image;
pub mod raster;
pub mod scene;
pub mod side_by_side;
pub mod svg;
pub mod teaching;
pub mod text;
pub mod triangles;

pub use camera::Camera;
pub use compare::{
    Comparison, GoldenError, GoldenOutcome, Tolerance, check_golden, compare as compare_images,
};
pub use display_list::{Color, DisplayList, Item, LabelPlacement, Shading, ToWorld, View};
pub use frame::RenderOptions;
pub use image::RgbaImage;
pub use raster::{RenderError, render};
pub use side_by_side::SideBySide;
pub use svg::to_svg;
