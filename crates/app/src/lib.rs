//! The Blossom editor and command-line tool (package `blossom-app`).
//!
//! The mathematics lives in the `blossom` crate and the display list with its headless back
//! ends in `blossom-render`; this crate holds the JSON formats, the document model, the
//! command line, the pictures of documents ([`picture`]) and, with the `gui` feature, the
//! editor window (egui painter and wgpu back ends of the same display lists).

pub mod cad;
pub mod cli;
pub mod document;
pub mod format;
#[cfg(feature = "gui")]
pub mod gui;
pub mod history;
pub mod lesson;
pub mod picture;
