//! The editor's workspaces as types. Each one says what it puts in the inspector below the
//! workspace switch, what it draws in the central area (its views and their interaction),
//! its facts in the status bar, its gestures in Help ▸ Shortcuts, and what File ▸ Export
//! writes from it. [`EditorApp`] keeps the document, the history, the files and the commands,
//! and hands each of those parts of a frame to the workspace on screen ([`of`]).
//!
//! * [`CompositionWorkspace`]: the domain of the surface beside the 3-D view of the composed
//!   curves (Lasser 1991, Theorem 1);
//! * [`FfdWorkspace`]: the 3-D view of the patches through the volume (Theorem 2);
//! * [`TrianglesWorkspace`]: the triangulation's plane
//!   beside the 3-D view of its patches (Farin 1980), in its own module with its state
//!   ([`super::TrianglesState`]).
//!
//! A new workspace is a [`Workspace`] variant (the document's `view.workspace`, see
//! docs/FORMATS.md), a type with this trait, and its arm in [`of`]; its commands go to
//! [`super::command::Command`] with [`super::command::Command::workspace`].

use super::EditorApp;
use super::TrianglesWorkspace;
use crate::document::Workspace;
use blossom_render::{DisplayList, RenderOptions};
use eframe::egui;

/// One workspace of the editor: the parts of a frame and of File ▸ Export it owns.
pub trait WorkspaceUi: Sync {
    /// Its name in Help ▸ Shortcuts.
    fn name(&self) -> &'static str;

    /// Its gestures and keys, for Help ▸ Shortcuts.
    fn gestures(&self) -> &'static [(&'static str, &'static str)];

    /// Its section of the inspector, below the workspace switch.
    fn inspector(&self, app: &mut EditorApp, ui: &mut egui::Ui);

    /// Its views, filling the central area, with their interaction.
    fn views(&self, app: &mut EditorApp, ui: &mut egui::Ui);

    /// Its facts in the status bar, each followed by a separator (the message comes after).
    fn status(&self, app: &mut EditorApp, ui: &mut egui::Ui);

    /// The 3-D picture File ▸ Export writes, in the light theme, and its size.
    fn export_3d(&self, app: &mut EditorApp) -> (DisplayList, RenderOptions);

    /// The plane picture File ▸ Export writes as the domain view, and its size.
    fn export_plane(&self, app: &mut EditorApp) -> (DisplayList, RenderOptions);

    /// Whether the workspace shows a plane view beside its 3-D view (File ▸ Export then
    /// writes the view chosen in [`EditorApp::export_view`]; else the 3-D view).
    fn has_plane_view(&self) -> bool {
        true
    }
}

/// The workspace type of `w`.
pub fn of(w: Workspace) -> &'static dyn WorkspaceUi {
    match w {
        Workspace::Composition => &CompositionWorkspace,
        Workspace::Ffd => &FfdWorkspace,
        Workspace::Triangles => &TrianglesWorkspace,
    }
}

/// The composition workspace: domain curves drawn in the parameter square of a surface, and
/// the 3-D view of the surface carrying the composed curves.
#[derive(Debug, Clone, Copy)]
pub struct CompositionWorkspace;

impl WorkspaceUi for CompositionWorkspace {
    fn name(&self) -> &'static str {
        "Composition"
    }

    fn gestures(&self) -> &'static [(&'static str, &'static str)] {
        super::command::COMPOSITION_SHORTCUTS
    }

    fn inspector(&self, app: &mut EditorApp, ui: &mut egui::Ui) {
        app.surface_inspector(ui);
        ui.separator();
        app.curves_inspector(ui);
        ui.separator();
        app.point_inspector(ui);
        ui.separator();
        app.teaching_inspector(ui);
    }

    fn views(&self, app: &mut EditorApp, ui: &mut egui::Ui) {
        let rect = ui.available_rect_before_wrap();
        let gap = 6.0;
        let half = (rect.width() - gap) / 2.0;
        let left = egui::Rect::from_min_size(rect.min, egui::vec2(half, rect.height()));
        let right = egui::Rect::from_min_max(egui::pos2(left.right() + gap, rect.top()), rect.max);
        app.update_derived();
        if app.stand_in_view(ui, rect, "3d") {
            ui.allocate_rect(rect, egui::Sense::hover());
            return;
        }
        app.domain_view(ui, left);
        app.view_3d(ui, right);
        ui.allocate_rect(rect, egui::Sense::hover());
    }

    fn status(&self, app: &mut EditorApp, ui: &mut egui::Ui) {
        app.surface_status(ui);
        app.curve_status(ui);
    }

    fn export_3d(&self, app: &mut EditorApp) -> (DisplayList, RenderOptions) {
        app.composition_export_3d()
    }

    fn export_plane(&self, app: &mut EditorApp) -> (DisplayList, RenderOptions) {
        app.composition_export_plane()
    }
}

/// The free-form deformation workspace: surfaces carried through a TP volume, exactly
/// (Lasser's Theorem 2) or by their control points alone.
#[derive(Debug, Clone, Copy)]
pub struct FfdWorkspace;

impl WorkspaceUi for FfdWorkspace {
    fn name(&self) -> &'static str {
        "Free-form deformation"
    }

    fn gestures(&self) -> &'static [(&'static str, &'static str)] {
        super::command::FFD_SHORTCUTS
    }

    fn inspector(&self, app: &mut EditorApp, ui: &mut egui::Ui) {
        app.ffd_inspector(ui);
    }

    fn views(&self, app: &mut EditorApp, ui: &mut egui::Ui) {
        let rect = ui.available_rect_before_wrap();
        app.update_derived();
        app.view_3d(ui, rect);
        ui.allocate_rect(rect, egui::Sense::hover());
    }

    fn status(&self, app: &mut EditorApp, ui: &mut egui::Ui) {
        app.surface_status(ui);
        app.ffd_status(ui);
        app.curve_status(ui);
    }

    fn export_3d(&self, app: &mut EditorApp) -> (DisplayList, RenderOptions) {
        app.composition_export_3d()
    }

    /// The composition's domain (the FFD workspace has no plane view of its own; a
    /// side-by-side export shows it beside the 3-D view).
    fn export_plane(&self, app: &mut EditorApp) -> (DisplayList, RenderOptions) {
        app.composition_export_plane()
    }

    fn has_plane_view(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every workspace has its own type: its own name and gestures for Help ▸ Shortcuts, and
    /// a plane view for File ▸ Export except the FFD workspace, which has only its 3-D view.
    #[test]
    fn each_workspace_has_its_own_type() {
        let all = [Workspace::Composition, Workspace::Ffd, Workspace::Triangles];
        let names: Vec<&str> = all.iter().map(|&w| of(w).name()).collect();
        assert_eq!(names, ["Composition", "Free-form deformation", "Triangles"]);
        for (i, &a) in all.iter().enumerate() {
            assert!(!of(a).gestures().is_empty(), "{a:?}");
            for &b in &all[i + 1..] {
                assert_ne!(of(a).gestures(), of(b).gestures(), "{a:?} and {b:?}");
            }
        }
        let planes: Vec<bool> = all.iter().map(|&w| of(w).has_plane_view()).collect();
        assert_eq!(planes, [true, false, true]);
    }
}
