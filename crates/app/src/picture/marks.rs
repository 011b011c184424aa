//! Marked points of a document's view (a lesson's targets and landmarks, docs/FORMATS.md §5.4):
//! a ring in the highlight colour around a dot, with the mark's label. The 3-D pictures draw
//! the world marks, the domain pictures the domain marks — in `blossom render` and in the
//! editor alike.

use crate::document::Mark;
use blossom::glam::DVec3;
use blossom_render::display_list::{Color, DisplayList, Item, LabelPlacement};

/// The colour of marks.
pub const MARK: Color = Color::rgb(230, 60, 140);

/// Adds the marks of `marks` that live in the domain (`domain`) or in the world.
pub fn items(l: &mut DisplayList, marks: &[Mark], domain: bool) {
    for m in marks.iter().filter(|m| m.domain == domain) {
        let p = DVec3::from_array(m.at);
        l.point(p, 7.0, MARK.with_alpha(90));
        l.point(p, 3.0, MARK);
        if !m.label.is_empty() {
            l.push(Item::Label {
                pos: p,
                text: m.label.clone(),
                size: 12.0,
                color: MARK,
                placement: LabelPlacement {
                    offset: (9.0, -9.0),
                    align: 0.0,
                },
            });
        }
    }
}
