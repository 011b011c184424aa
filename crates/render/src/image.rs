//! An RGBA8 image (straight, not premultiplied alpha, rows top to bottom) with PNG I/O.

use std::path::Path;
use tiny_skia::{ColorU8, IntSize, Pixmap};

/// Failure to read or write a PNG.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// File system error.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The bytes are not a PNG tiny-skia can read, or encoding failed.
    #[error("{0}")]
    Png(String),
}

/// An RGBA8 image: `pixels[4 * (y * width + x) + c]`, straight alpha.
#[derive(Clone, PartialEq, Eq)]
pub struct RgbaImage {
    width: u32,
    height: u32,
    pixels: Vec<u8>,
}

impl std::fmt::Debug for RgbaImage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "RgbaImage({}×{})", self.width, self.height)
    }
}

impl RgbaImage {
    /// An image from its bytes; `None` unless `pixels.len() == 4 · width · height`.
    pub fn from_raw(width: u32, height: u32, pixels: Vec<u8>) -> Option<Self> {
        (pixels.len() as u64 == 4 * width as u64 * height as u64).then_some(RgbaImage {
            width,
            height,
            pixels,
        })
    }

    /// A `width` × `height` image filled with one colour.
    pub fn filled(width: u32, height: u32, rgba: [u8; 4]) -> Self {
        let n = width as usize * height as usize;
        RgbaImage {
            width,
            height,
            pixels: rgba.repeat(n),
        }
    }

    pub(crate) fn from_pixmap(pm: Pixmap) -> Self {
        let (width, height) = (pm.width(), pm.height());
        RgbaImage {
            width,
            height,
            pixels: pm.take_demultiplied(),
        }
    }

    fn to_pixmap(&self) -> Option<Pixmap> {
        let size = IntSize::from_wh(self.width, self.height)?;
        let data = self
            .pixels
            .chunks_exact(4)
            .flat_map(|p| {
                let c = ColorU8::from_rgba(p[0], p[1], p[2], p[3]).premultiply();
                [c.red(), c.green(), c.blue(), c.alpha()]
            })
            .collect();
        Pixmap::from_vec(data, size)
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The RGBA bytes, row by row.
    pub fn as_raw(&self) -> &[u8] {
        &self.pixels
    }

    /// The pixel at (x, y) (panics outside the image, like slice indexing).
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) outside {self:?}"
        );
        let i = 4 * (y as usize * self.width as usize + x as usize);
        [
            self.pixels[i],
            self.pixels[i + 1],
            self.pixels[i + 2],
            self.pixels[i + 3],
        ]
    }

    /// Sets the pixel at (x, y) (panics outside the image).
    pub fn set_pixel(&mut self, x: u32, y: u32, rgba: [u8; 4]) {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) outside {self:?}"
        );
        let i = 4 * (y as usize * self.width as usize + x as usize);
        self.pixels[i..i + 4].copy_from_slice(&rgba);
    }

    /// PNG bytes (deterministic for the same image).
    pub fn encode_png(&self) -> Result<Vec<u8>, ImageError> {
        let pm = self
            .to_pixmap()
            .ok_or_else(|| ImageError::Png(format!("cannot encode an empty image {self:?}")))?;
        pm.encode_png().map_err(|e| ImageError::Png(e.to_string()))
    }

    /// Reads an image from PNG bytes.
    pub fn decode_png(bytes: &[u8]) -> Result<Self, ImageError> {
        let pm = Pixmap::decode_png(bytes).map_err(|e| ImageError::Png(e.to_string()))?;
        Ok(RgbaImage::from_pixmap(pm))
    }

    /// Writes the image as a PNG file.
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<(), ImageError> {
        let path = path.as_ref();
        let bytes = self.encode_png()?;
        std::fs::write(path, bytes).map_err(|source| ImageError::Io {
            path: path.display().to_string(),
            source,
        })
    }

    /// Reads a PNG file.
    pub fn load_png(path: impl AsRef<Path>) -> Result<Self, ImageError> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|source| ImageError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Self::decode_png(&bytes).map_err(|e| ImageError::Png(format!("{}: {e}", path.display())))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_round_trip_of_an_opaque_image() {
        let mut img = RgbaImage::filled(5, 3, [10, 20, 30, 255]);
        img.set_pixel(4, 2, [200, 100, 0, 255]);
        let back = RgbaImage::decode_png(&img.encode_png().unwrap()).unwrap();
        assert_eq!(back, img);
        assert_eq!(back.pixel(4, 2), [200, 100, 0, 255]);
        assert!(RgbaImage::from_raw(2, 2, vec![0; 15]).is_none());
        assert!(RgbaImage::decode_png(b"not a png").is_err());
    }
}
