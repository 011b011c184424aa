//! Pictures of documents: the code that turns a document (and the view state it carries) into
//! display lists of [`blossom_render`], which every back end then draws — the PNG and SVG of
//! `blossom render` and File ▸ Export, the editor's wgpu view and its egui painter fallback.
//!
//! * [`scene`]: a whole document ([`scene::Scene`], [`scene::display_list_from_document`]):
//!   surfaces, composed curves (Lasser's Theorems 1–4, §V), FFD lattices, triangulations.
//! * [`editor`]: the editor's views (composition, FFD and triangles workspaces) from the
//!   document, its [`derived`] results and an explicit view state: what the window shows under
//!   its interaction overlay, File ▸ Export writes and `blossom render --workspace` draws.
//! * [`derived`]: the results the views read (composed curves, tessellations, deformed FFD
//!   surfaces, the teaching construction), computed in one place and cached.
//! * [`animation`]: frames of Lasser's construction, de Casteljau evaluations and lessons.
//! * [`figures`]: construction figures of Farin's paper (de Casteljau schemes, Figs. 1, 5, 8,
//!   10, the Theorem 11 configurations).
//! * [`marks`]: marked points of the view (a lesson's targets).
//! * [`teaching`]: Lasser's construction stages (Figs. 2a–2f) for the teaching view.
//! * [`triangles`]: triangulations — Bézier patches, C^r badges, Clough–Tocher splits.
//! * [`error`]: [`error::SceneError`], what every picture returns when it cannot be drawn.

pub mod animation;
pub mod derived;
pub mod editor;
pub mod error;
pub mod figures;
pub mod marks;
pub mod scene;
pub mod teaching;
pub mod triangles;
