//! Animations for slides: a sequence of rendered frames as an animated PNG (APNG, the `png`
//! crate's encoder) or an animated GIF (the `gif` crate, colours reduced to 256 per frame by
//! its NeuQuant quantiser). The frames are images of display lists drawn by [`crate::render`],
//! so an animation shows exactly what the still pictures show.

use crate::image::RgbaImage;

/// An animation that cannot be encoded.
#[derive(Debug, thiserror::Error)]
pub enum AnimationError {
    /// No frames, or frames of different sizes.
    #[error("{0}")]
    Frames(String),
    /// The encoder failed.
    #[error("{0}")]
    Encode(String),
}

fn check(frames: &[RgbaImage]) -> Result<(u32, u32), AnimationError> {
    let first = frames
        .first()
        .ok_or_else(|| AnimationError::Frames("an animation needs at least one frame".into()))?;
    let (w, h) = (first.width(), first.height());
    if let Some(k) = frames
        .iter()
        .position(|f| f.width() != w || f.height() != h)
    {
        return Err(AnimationError::Frames(format!(
            "frame {} is {}x{}, the first {w}x{h}",
            k + 1,
            frames[k].width(),
            frames[k].height()
        )));
    }
    Ok((w, h))
}

/// An animated PNG that shows each frame for `delay_ms` milliseconds and loops forever.
/// Viewers without APNG support show the first frame.
pub fn encode_apng(frames: &[RgbaImage], delay_ms: u16) -> Result<Vec<u8>, AnimationError> {
    let (w, h) = check(frames)?;
    let e = |e: png::EncodingError| AnimationError::Encode(e.to_string());
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_animated(frames.len() as u32, 0).map_err(e)?;
        enc.set_frame_delay(delay_ms, 1000).map_err(e)?;
        let mut writer = enc.write_header().map_err(e)?;
        for f in frames {
            writer.write_image_data(f.as_raw()).map_err(e)?;
        }
        writer.finish().map_err(e)?;
    }
    Ok(out)
}

/// An animated GIF that shows each frame for `delay_ms` milliseconds (GIF counts in
/// hundredths of a second) and loops forever.
pub fn encode_gif(frames: &[RgbaImage], delay_ms: u16) -> Result<Vec<u8>, AnimationError> {
    let (w, h) = check(frames)?;
    let (gw, gh) = (
        u16::try_from(w).map_err(|_| {
            AnimationError::Frames(format!("GIF frames are at most 65535 pixels wide, not {w}"))
        })?,
        u16::try_from(h).map_err(|_| {
            AnimationError::Frames(format!("GIF frames are at most 65535 pixels high, not {h}"))
        })?,
    );
    let e = |e: gif::EncodingError| AnimationError::Encode(e.to_string());
    let mut out = Vec::new();
    {
        let mut enc = gif::Encoder::new(&mut out, gw, gh, &[]).map_err(e)?;
        enc.set_repeat(gif::Repeat::Infinite).map_err(e)?;
        for f in frames {
            let mut rgba = f.as_raw().to_vec();
            let mut frame = gif::Frame::from_rgba_speed(gw, gh, &mut rgba, 10);
            frame.delay = delay_ms.div_ceil(10);
            enc.write_frame(&frame).map_err(e)?;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames() -> Vec<RgbaImage> {
        [[255, 0, 0, 255], [0, 0, 255, 255]]
            .into_iter()
            .map(|c| RgbaImage::filled(8, 6, c))
            .collect()
    }

    #[test]
    fn apng_holds_every_frame() {
        let bytes = encode_apng(&frames(), 500).unwrap();
        let dec = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut r = dec.read_info().unwrap();
        let ctl = r.info().animation_control.unwrap();
        assert_eq!(ctl.num_frames, 2);
        let mut buf = vec![0; r.output_buffer_size().unwrap()];
        let mut colours = Vec::new();
        for _ in 0..2 {
            r.next_frame(&mut buf).unwrap();
            colours.push([buf[0], buf[1], buf[2]]);
        }
        assert_eq!(colours, [[255, 0, 0], [0, 0, 255]]);
    }

    #[test]
    fn gif_holds_every_frame() {
        let bytes = encode_gif(&frames(), 500).unwrap();
        let mut opts = gif::DecodeOptions::new();
        opts.set_color_output(gif::ColorOutput::RGBA);
        let mut d = opts.read_info(std::io::Cursor::new(bytes)).unwrap();
        let mut colours = Vec::new();
        while let Some(f) = d.read_next_frame().unwrap() {
            assert_eq!(f.delay, 50);
            colours.push([f.buffer[0], f.buffer[1], f.buffer[2]]);
        }
        assert_eq!(colours.len(), 2);
        assert!(colours[0][0] > 200 && colours[0][2] < 50, "{colours:?}");
        assert!(colours[1][2] > 200 && colours[1][0] < 50, "{colours:?}");
    }

    #[test]
    fn frames_of_different_sizes_are_refused() {
        let mut f = frames();
        f.push(RgbaImage::filled(4, 4, [0; 4]));
        assert!(
            encode_gif(&f, 100)
                .unwrap_err()
                .to_string()
                .contains("frame 3")
        );
        assert!(encode_apng(&[], 100).is_err());
    }
}
