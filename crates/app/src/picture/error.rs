//! The error of the pictures: a scene or an object that cannot be drawn. In a file of its
//! own, so that the pictures that return it (`scene`, `figures`, `triangles`) need not import
//! one another for it.

use crate::format::FormatError;

/// A scene that cannot be drawn; the message names the object.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct SceneError(pub String);

impl From<FormatError> for SceneError {
    fn from(e: FormatError) -> Self {
        SceneError(e.0)
    }
}
