//! The Blossom editor and command-line tool (package `blossom-app`).
//!
//! The mathematics lives in the `blossom` crate; this crate holds the JSON formats, the
//! command line, the document model, the display list and its back ends (egui window,
//! tiny-skia raster).

pub mod cli;
pub mod document;
pub mod format;
#[cfg(feature = "gui")]
pub mod gui;
pub mod history;
pub mod render;
