//! Comparing images with a tolerance, and golden-image (screenshot) tests.
//!
//! A pixel *differs* when any of its four channels differs by more than
//! [`Tolerance::channel`]. Two images *match* when at most [`Tolerance::max_fraction`] of
//! their pixels differ **and** no connected cluster of differing pixels (8-neighbourhood) has
//! more than [`Tolerance::max_cluster`] pixels. Antialiasing noise on another CPU shows up as
//! scattered single pixels along edges, which both rules absorb; a changed digit in a label,
//! a curve moved by a pixel or a recoloured item is a connected run of pixels, which the
//! cluster rule rejects even when it is far below the pixel fraction. [`compare`] also paints
//! a diff image: the expected picture faded to light grey, differing pixels in red, pixels
//! that differ only within the tolerance in orange.
//!
//! [`check_golden`] is the screenshot test: it compares an image with a golden PNG; on a
//! mismatch it writes `<name>.new.png` (the image) and `<name>.diff.png` next to the golden
//! and returns an error naming both.
//!
//! # Updating goldens
//! The environment variable `UPDATE_SNAPSHOTS` lets a check write goldens ([`UpdateMode`]):
//! `UPDATE_SNAPSHOTS=missing` writes only the goldens that do not exist yet (a new scene's)
//! and still fails on every one that differs; `UPDATE_SNAPSHOTS=1` writes the goldens that are
//! missing or differ beyond the tolerance. A golden that matches is never rewritten, so small
//! drifts below the tolerance do not pile up unseen, and each check that wrote a file says so
//! ([`GoldenOutcome::Updated`], which the tests list). With `CI` set, an update is refused
//! ([`UpdateRefused`]): CI checks the goldens, it never blesses them.

use super::image::{ImageError, RgbaImage};
use std::path::{Path, PathBuf};

/// How different two images may be and still match.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Largest absolute difference of a channel (0–255) for a pixel to count as equal.
    pub channel: u8,
    /// Largest fraction (0–1) of differing pixels for the images to match.
    pub max_fraction: f64,
    /// Largest connected cluster (8-neighbourhood) of differing pixels for the images to
    /// match.
    pub max_cluster: usize,
}

impl Tolerance {
    /// Byte-for-byte equality.
    pub const EXACT: Tolerance = Tolerance {
        channel: 0,
        max_fraction: 0.0,
        max_cluster: 0,
    };

    /// Only the pixel fraction counts (no cluster limit): for comparisons of pictures that
    /// are expected to differ locally, such as two rasterisations of one drawing.
    pub const fn fraction_only(channel: u8, max_fraction: f64) -> Tolerance {
        Tolerance {
            channel,
            max_fraction,
            max_cluster: usize::MAX,
        }
    }
}

impl Default for Tolerance {
    /// Channels within 16/255, at most 0.1 % of the pixels beyond that, and no cluster of
    /// more than 3 connected differing pixels: absorbs scattered antialiasing differences
    /// between CPUs, catches a one-digit label change, a one-pixel move or a colour change.
    fn default() -> Self {
        Tolerance {
            channel: 16,
            max_fraction: 0.001,
            max_cluster: 3,
        }
    }
}

/// The result of comparing two images of the same size.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// Number of pixels that differ beyond the channel tolerance.
    pub differing: usize,
    /// Number of pixels compared.
    pub total: usize,
    /// The largest channel difference anywhere.
    pub max_channel_diff: u8,
    /// Pixel count of the largest connected cluster of differing pixels (8-neighbourhood).
    pub largest_cluster: usize,
    /// A pixel of that cluster, (x, y) from the top left (None when nothing differs).
    pub cluster_at: Option<(u32, u32)>,
    /// The diff image (see the module documentation).
    pub diff: RgbaImage,
    /// The tolerance used.
    pub tolerance: Tolerance,
}

impl Comparison {
    /// The fraction of differing pixels.
    pub fn fraction(&self) -> f64 {
        self.differing as f64 / self.total.max(1) as f64
    }

    /// Whether the images match within the tolerance.
    pub fn matches(&self) -> bool {
        self.fraction() <= self.tolerance.max_fraction
            && self.largest_cluster <= self.tolerance.max_cluster
    }
}

impl std::fmt::Display for Comparison {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} of {} pixels ({:.4} %) differ by more than {} (largest channel difference {}; \
             allowed {:.4} %); largest connected cluster {} pixels",
            self.differing,
            self.total,
            100.0 * self.fraction(),
            self.tolerance.channel,
            self.max_channel_diff,
            100.0 * self.tolerance.max_fraction,
            self.largest_cluster,
        )?;
        if let Some((x, y)) = self.cluster_at {
            write!(f, " at ({x}, {y})")?;
        }
        write!(
            f,
            " (allowed {})",
            if self.tolerance.max_cluster == usize::MAX {
                "any".to_string()
            } else {
                self.tolerance.max_cluster.to_string()
            }
        )
    }
}

/// Images that cannot be compared.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("image sizes differ: {actual:?} vs expected {expected:?}")]
pub struct SizeMismatch {
    /// (width, height) of the actual image.
    pub actual: (u32, u32),
    /// (width, height) of the expected image.
    pub expected: (u32, u32),
}

/// Compares `actual` with `expected` pixel by pixel.
pub fn compare(
    actual: &RgbaImage,
    expected: &RgbaImage,
    tolerance: Tolerance,
) -> Result<Comparison, SizeMismatch> {
    let (w, h) = (expected.width(), expected.height());
    if (actual.width(), actual.height()) != (w, h) {
        return Err(SizeMismatch {
            actual: (actual.width(), actual.height()),
            expected: (w, h),
        });
    }
    let mut diff = Vec::with_capacity(expected.as_raw().len());
    let mut mask = vec![false; w as usize * h as usize];
    let mut differing = 0;
    let mut max_channel_diff = 0u8;
    for (k, (a, e)) in actual
        .as_raw()
        .chunks_exact(4)
        .zip(expected.as_raw().chunks_exact(4))
        .enumerate()
    {
        let d = (0..4).map(|c| a[c].abs_diff(e[c])).max().unwrap_or(0);
        max_channel_diff = max_channel_diff.max(d);
        let px = if d > tolerance.channel {
            differing += 1;
            mask[k] = true;
            [255, 0, 0, 255]
        } else if d > 0 {
            [255, 170, 60, 255]
        } else {
            // Faded luma of the expected pixel.
            let luma = (0.299 * e[0] as f64 + 0.587 * e[1] as f64 + 0.114 * e[2] as f64) / 255.0;
            let g = (190.0 + 65.0 * luma).round() as u8;
            [g, g, g, 255]
        };
        diff.extend_from_slice(&px);
    }
    let (largest_cluster, cluster_at) = largest_cluster(&mask, w as usize, h as usize);
    Ok(Comparison {
        differing,
        total: w as usize * h as usize,
        max_channel_diff,
        largest_cluster,
        cluster_at,
        diff: RgbaImage::from_raw(w, h, diff).expect("diff has the size of the inputs"),
        tolerance,
    })
}

/// The size of the largest 8-connected component of `mask` (a `w`×`h` row-major grid) and
/// one of its pixels, by an iterative flood fill.
fn largest_cluster(mask: &[bool], w: usize, h: usize) -> (usize, Option<(u32, u32)>) {
    let mut seen = vec![false; mask.len()];
    let mut best = (0, None);
    let mut stack = Vec::new();
    for start in 0..mask.len() {
        if !mask[start] || seen[start] {
            continue;
        }
        seen[start] = true;
        stack.push(start);
        let mut size = 0;
        while let Some(k) = stack.pop() {
            size += 1;
            let (x, y) = (k % w, k / w);
            for dy in -1i64..=1 {
                for dx in -1i64..=1 {
                    let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                    if nx < 0 || ny < 0 || nx >= w as i64 || ny >= h as i64 {
                        continue;
                    }
                    let n = ny as usize * w + nx as usize;
                    if mask[n] && !seen[n] {
                        seen[n] = true;
                        stack.push(n);
                    }
                }
            }
        }
        if size > best.0 {
            best = (size, Some(((start % w) as u32, (start / w) as u32)));
        }
    }
    best
}

/// What a golden check may write ([`update_mode`] reads it from `UPDATE_SNAPSHOTS`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UpdateMode {
    /// Compare only (unset, empty, `0` or `false`): a missing or differing golden fails.
    Check,
    /// `missing`: write the goldens that do not exist yet; a differing one still fails.
    Missing,
    /// Any other value (`1`): write the goldens that are missing or differ; a matching one is
    /// left as it is.
    Differing,
}

impl UpdateMode {
    /// The mode that `UPDATE_SNAPSHOTS` = `value` asks for (`None`: unset).
    pub fn from_value(value: Option<&str>) -> UpdateMode {
        match value.map(str::trim) {
            None | Some("" | "0") => UpdateMode::Check,
            Some(v) if v.eq_ignore_ascii_case("false") => UpdateMode::Check,
            Some(v) if v.eq_ignore_ascii_case("missing") => UpdateMode::Missing,
            Some(_) => UpdateMode::Differing,
        }
    }

    /// The mode for `UPDATE_SNAPSHOTS` = `value` when `CI` = `ci`: an update is refused in
    /// CI (a `CI` that is set and not empty, `0` or `false`).
    pub fn checked(value: Option<&str>, ci: Option<&str>) -> Result<UpdateMode, UpdateRefused> {
        let mode = UpdateMode::from_value(value);
        let in_ci = UpdateMode::from_value(ci) != UpdateMode::Check;
        if mode != UpdateMode::Check && in_ci {
            return Err(UpdateRefused {
                value: value.unwrap_or_default().to_string(),
                ci: ci.unwrap_or_default().to_string(),
            });
        }
        Ok(mode)
    }
}

/// `UPDATE_SNAPSHOTS` asked to write goldens while `CI` is set.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "UPDATE_SNAPSHOTS={value} is refused because CI={ci} is set: CI checks the goldens and \
     never writes them; update them on a workstation and look at every one before committing"
)]
pub struct UpdateRefused {
    /// The value of `UPDATE_SNAPSHOTS`.
    pub value: String,
    /// The value of `CI`.
    pub ci: String,
}

/// The update mode of this process, from `UPDATE_SNAPSHOTS` and `CI`.
pub fn update_mode() -> Result<UpdateMode, UpdateRefused> {
    let var = |name: &str| std::env::var(name).ok();
    UpdateMode::checked(var("UPDATE_SNAPSHOTS").as_deref(), var("CI").as_deref())
}

/// Why a check wrote a golden.
#[derive(Debug, Clone, PartialEq)]
pub enum UpdateReason {
    /// There was none.
    Missing,
    /// The old one differed; what differed.
    Differed(String),
}

impl std::fmt::Display for UpdateReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            UpdateReason::Missing => write!(f, "was missing"),
            UpdateReason::Differed(what) => write!(f, "differed: {what}"),
        }
    }
}

/// What [`check_golden`] did when it succeeded.
#[derive(Debug, Clone, PartialEq)]
pub enum GoldenOutcome {
    /// The image matched the golden (which was left as it is).
    Matched(Comparison),
    /// An update was asked for and the golden was missing or differed: it was written.
    Updated {
        /// The golden written.
        golden: PathBuf,
        /// Why.
        reason: UpdateReason,
    },
}

/// A failed golden-image check.
#[derive(Debug, thiserror::Error)]
pub enum GoldenError {
    /// The image differs from the golden; the new image and the diff were written.
    #[error(
        "{golden} does not match: {summary}; wrote {new} and {diff} (look at them; \
         UPDATE_SNAPSHOTS=1 writes the goldens that differ)"
    )]
    Mismatch {
        /// The golden file.
        golden: String,
        /// What differs.
        summary: String,
        /// Where the new image was written.
        new: String,
        /// Where the diff image was written.
        diff: String,
    },
    /// There is no golden yet; the new image was written.
    #[error(
        "{golden} is missing; wrote {new} (look at it; UPDATE_SNAPSHOTS=missing writes the \
         missing goldens only)"
    )]
    Missing {
        /// The golden file expected.
        golden: String,
        /// Where the new image was written.
        new: String,
    },
    /// An update was asked for in CI.
    #[error("{0}")]
    Refused(#[from] UpdateRefused),
    /// Reading or writing a PNG failed.
    #[error("{0}")]
    Image(#[from] ImageError),
}

/// `<dir>/<stem>.<suffix>.png` beside the golden `<dir>/<stem>.png`.
pub fn sibling(golden: &Path, suffix: &str) -> PathBuf {
    let stem = golden
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    golden.with_file_name(format!("{stem}.{suffix}.png"))
}

/// Compares `image` with the golden PNG at `golden` in the update mode of the environment
/// ([`update_mode`]; see the module documentation).
pub fn check_golden(
    image: &RgbaImage,
    golden: &Path,
    tolerance: Tolerance,
) -> Result<GoldenOutcome, GoldenError> {
    check_golden_in(image, golden, tolerance, update_mode()?)
}

/// [`check_golden`] in the update mode `mode`.
pub fn check_golden_in(
    image: &RgbaImage,
    golden: &Path,
    tolerance: Tolerance,
    mode: UpdateMode,
) -> Result<GoldenOutcome, GoldenError> {
    let new = sibling(golden, "new");
    let diff = sibling(golden, "diff");
    let clean = || {
        let _ = std::fs::remove_file(&new);
        let _ = std::fs::remove_file(&diff);
    };
    let write = |reason: UpdateReason| -> Result<GoldenOutcome, GoldenError> {
        if let Some(dir) = golden.parent() {
            std::fs::create_dir_all(dir).map_err(|source| ImageError::Io {
                path: dir.display().to_string(),
                source,
            })?;
        }
        image.save_png(golden)?;
        clean();
        Ok(GoldenOutcome::Updated {
            golden: golden.to_path_buf(),
            reason,
        })
    };
    if !golden.exists() {
        if mode != UpdateMode::Check {
            return write(UpdateReason::Missing);
        }
        image.save_png(&new)?;
        return Err(GoldenError::Missing {
            golden: golden.display().to_string(),
            new: new.display().to_string(),
        });
    }
    let expected = RgbaImage::load_png(golden)?;
    let compared = compare(image, &expected, tolerance);
    if let Ok(c) = &compared
        && c.matches()
    {
        clean();
        return Ok(GoldenOutcome::Matched(c.clone()));
    }
    let summary = match &compared {
        Ok(c) => c.to_string(),
        Err(e) => e.to_string(),
    };
    if mode == UpdateMode::Differing {
        return write(UpdateReason::Differed(summary));
    }
    match compared {
        Ok(c) => c.diff.save_png(&diff)?,
        // No pixelwise diff for different sizes: the diff image is the golden itself.
        Err(_) => expected.save_png(&diff)?,
    }
    image.save_png(&new)?;
    Err(GoldenError::Mismatch {
        golden: golden.display().to_string(),
        summary,
        new: new.display().to_string(),
        diff: diff.display().to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tolerance_counts_pixels_beyond_the_channel_limit() {
        let a = RgbaImage::filled(10, 10, [100, 100, 100, 255]);
        let mut b = a.clone();
        b.set_pixel(1, 1, [110, 100, 100, 255]); // within 16
        b.set_pixel(2, 2, [100, 140, 100, 255]); // beyond
        let c = compare(&b, &a, Tolerance::default()).unwrap();
        assert_eq!((c.differing, c.total, c.max_channel_diff), (1, 100, 40));
        assert!(!c.matches()); // 1 % > 0.1 %
        assert_eq!(c.diff.pixel(2, 2), [255, 0, 0, 255]);
        assert_eq!(c.diff.pixel(1, 1), [255, 170, 60, 255]);
        let loose = Tolerance {
            channel: 16,
            max_fraction: 0.01,
            max_cluster: 3,
        };
        assert!(compare(&b, &a, loose).unwrap().matches());
        assert!(!compare(&b, &a, Tolerance::EXACT).unwrap().matches());
        assert!(compare(&a, &a, Tolerance::EXACT).unwrap().matches());
        let small = RgbaImage::filled(3, 10, [0, 0, 0, 255]);
        assert!(compare(&small, &a, Tolerance::default()).is_err());
    }

    /// The cluster rule: scattered single pixels pass, a connected block of four fails even
    /// though it is far below the pixel fraction.
    #[test]
    fn connected_clusters_fail_scattered_noise_passes() {
        let a = RgbaImage::filled(200, 200, [255, 255, 255, 255]);
        let mut noise = a.clone();
        for k in 0..30u32 {
            // 30 isolated pixels (0.075 %), none touching another.
            noise.set_pixel((k * 37) % 190 + 3, (k * 53) % 190 + 3, [0, 0, 0, 255]);
        }
        let c = compare(&noise, &a, Tolerance::default()).unwrap();
        assert_eq!((c.differing, c.largest_cluster), (30, 1));
        assert!(c.matches(), "{c}");
        // A 2×2 block (a digit's stroke, a moved point): 4 pixels = 0.01 %, and it fails.
        let mut block = a.clone();
        for (x, y) in [(50, 60), (51, 60), (50, 61), (51, 61)] {
            block.set_pixel(x, y, [0, 0, 0, 255]);
        }
        let c = compare(&block, &a, Tolerance::default()).unwrap();
        assert_eq!(
            (c.differing, c.largest_cluster, c.cluster_at),
            (4, 4, Some((50, 60)))
        );
        assert!(!c.matches());
        assert!(
            c.to_string()
                .contains("largest connected cluster 4 pixels at (50, 60)")
        );
        // Diagonal neighbours connect (8-neighbourhood).
        let mut diag = a.clone();
        for k in 0..4 {
            diag.set_pixel(10 + k, 10 + k, [0, 0, 0, 255]);
        }
        assert_eq!(
            compare(&diag, &a, Tolerance::default())
                .unwrap()
                .largest_cluster,
            4
        );
        // Without the cluster limit only the fraction counts.
        let only = Tolerance::fraction_only(16, 0.001);
        assert!(compare(&block, &a, only).unwrap().matches());
    }

    #[test]
    fn sibling_names() {
        let g = Path::new("/x/snapshots/lasser_fig1.png");
        assert_eq!(
            sibling(g, "new"),
            Path::new("/x/snapshots/lasser_fig1.new.png")
        );
        assert_eq!(
            sibling(g, "diff"),
            Path::new("/x/snapshots/lasser_fig1.diff.png")
        );
    }

    fn temp_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("blossom-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// The failure path, whatever `UPDATE_SNAPSHOTS` says: the mode is given.
    #[test]
    fn golden_check_writes_new_and_diff_on_mismatch() {
        let dir = temp_dir("golden");
        let golden = dir.join("g.png");
        let a = RgbaImage::filled(8, 8, [0, 0, 0, 255]);
        let check = |img: &RgbaImage| {
            check_golden_in(img, &golden, Tolerance::default(), UpdateMode::Check)
        };
        // Missing golden.
        let e = check(&a).unwrap_err();
        assert!(matches!(e, GoldenError::Missing { .. }), "{e}");
        assert!(sibling(&golden, "new").exists());
        assert!(!golden.exists(), "a check never writes the golden");
        // Matching golden: clean up the stale files.
        a.save_png(&golden).unwrap();
        let ok = check(&a).unwrap();
        assert!(matches!(ok, GoldenOutcome::Matched(_)));
        assert!(!sibling(&golden, "new").exists());
        // Mismatch: both files are written and named.
        let mut b = a.clone();
        b.set_pixel(3, 3, [255, 255, 255, 255]);
        let e = check(&b).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("g.new.png") && msg.contains("g.diff.png"),
            "{msg}"
        );
        let diff = RgbaImage::load_png(sibling(&golden, "diff")).unwrap();
        assert_eq!(diff.pixel(3, 3), [255, 0, 0, 255]);
        assert_eq!(RgbaImage::load_png(sibling(&golden, "new")).unwrap(), b);
        assert_eq!(
            RgbaImage::load_png(&golden).unwrap(),
            a,
            "the golden is untouched"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// An update writes only what is missing or differs, and says why; a matching golden is
    /// left byte for byte, also when the image differs within the tolerance; `missing` writes
    /// a new golden and still fails on a differing one.
    #[test]
    fn an_update_writes_only_missing_or_differing_goldens() {
        let dir = temp_dir("golden-update");
        let golden = dir.join("g.png");
        let a = RgbaImage::filled(40, 40, [0, 0, 0, 255]);
        let run = |img: &RgbaImage, mode| check_golden_in(img, &golden, Tolerance::default(), mode);
        let out = run(&a, UpdateMode::Missing).unwrap();
        assert_eq!(
            out,
            GoldenOutcome::Updated {
                golden: golden.clone(),
                reason: UpdateReason::Missing
            }
        );
        assert_eq!(RgbaImage::load_png(&golden).unwrap(), a);
        // One pixel off: within the tolerance, so it matches, and the golden stays as it was.
        let mut near = a.clone();
        near.set_pixel(5, 5, [255, 255, 255, 255]);
        let bytes = std::fs::read(&golden).unwrap();
        assert!(matches!(
            run(&near, UpdateMode::Differing).unwrap(),
            GoldenOutcome::Matched(_)
        ));
        assert_eq!(
            std::fs::read(&golden).unwrap(),
            bytes,
            "a matching golden is not rewritten"
        );
        // A block of four differs beyond the tolerance: `missing` fails, `1` writes it.
        let mut far = a.clone();
        for (x, y) in [(10, 10), (11, 10), (10, 11), (11, 11)] {
            far.set_pixel(x, y, [255, 255, 255, 255]);
        }
        assert!(matches!(
            run(&far, UpdateMode::Missing).unwrap_err(),
            GoldenError::Mismatch { .. }
        ));
        assert_eq!(std::fs::read(&golden).unwrap(), bytes);
        match run(&far, UpdateMode::Differing).unwrap() {
            GoldenOutcome::Updated {
                reason: UpdateReason::Differed(what),
                ..
            } => {
                assert!(what.contains("cluster 4 pixels"), "{what}")
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(RgbaImage::load_png(&golden).unwrap(), far);
        assert!(!sibling(&golden, "new").exists() && !sibling(&golden, "diff").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_update_mode_is_read_from_its_value_and_refused_in_ci() {
        use UpdateMode::*;
        for (v, m) in [
            (None, Check),
            (Some(""), Check),
            (Some("0"), Check),
            (Some("FALSE"), Check),
            (Some("missing"), Missing),
            (Some("1"), Differing),
            (Some("yes"), Differing),
        ] {
            assert_eq!(UpdateMode::from_value(v), m, "{v:?}");
            assert_eq!(UpdateMode::checked(v, None), Ok(m));
            assert_eq!(UpdateMode::checked(v, Some("0")), Ok(m), "CI=0 is not CI");
        }
        assert_eq!(
            UpdateMode::checked(None, Some("true")),
            Ok(Check),
            "CI checks"
        );
        let e = UpdateMode::checked(Some("1"), Some("true")).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("UPDATE_SNAPSHOTS=1 is refused because CI=true"),
            "{e}"
        );
        assert!(UpdateMode::checked(Some("missing"), Some("1")).is_err());
    }
}
