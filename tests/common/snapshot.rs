//! The one image tolerance shared by every snapshot test (renderer and app).
//!
//! A pixel *differs* when any channel differs by more than [`CHANNEL_TOLERANCE`] (8-bit
//! counts); an image matches when at most [`MAX_DIFFERING_FRACTION`] of its pixels differ
//! and the sizes agree. The channel tolerance absorbs rasteriser rounding of antialiased
//! edges and glyph coverage; the fraction allows a few edge pixels to flip, while anything
//! visible (a moved curve, a missing label, a wrong colour on a region) fails.
//!
//! References live in `tests/snapshots/NAME.BACKEND.png` (backends rasterise edges
//! differently, see ../shared/design/STACK.md). `UPDATE_SNAPSHOTS=1` rewrites them; a
//! failure writes `target/snapshots/NAME.new.png` and `NAME.diff.png`.

use std::path::PathBuf;

use image::RgbaImage;

/// Largest per-channel difference that still counts as the same pixel.
pub const CHANNEL_TOLERANCE: u8 = 24;
/// Largest fraction of differing pixels for a match.
pub const MAX_DIFFERING_FRACTION: f64 = 0.002;

/// Pixels that differ, and a diff image (differing pixels red over a faded copy).
pub fn diff_images(actual: &RgbaImage, expected: &RgbaImage) -> (usize, RgbaImage) {
    let (w, h) = actual.dimensions();
    let mut diff = RgbaImage::new(w, h);
    let mut n = 0;
    for (x, y, a) in actual.enumerate_pixels() {
        let e = expected.get_pixel(x, y);
        let differs =
            a.0.iter()
                .zip(e.0.iter())
                .any(|(p, q)| p.abs_diff(*q) > CHANNEL_TOLERANCE);
        if differs {
            n += 1;
            diff.put_pixel(x, y, image::Rgba([255, 0, 0, 255]));
        } else {
            let g = (a.0[0] as u16 + a.0[1] as u16 + a.0[2] as u16) / 3;
            let g = (192 + g / 4) as u8;
            diff.put_pixel(x, y, image::Rgba([g, g, g, 255]));
        }
    }
    (n, diff)
}

/// Compare with the stored reference; `Err` explains the mismatch (and where the new and
/// diff images went).
pub fn check_snapshot(name: &str, backend: &str, actual: &RgbaImage) -> Result<(), String> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let reference = root
        .join("tests/snapshots")
        .join(format!("{name}.{backend}.png"));
    let out_dir = root.join("target/snapshots");
    if std::env::var("UPDATE_SNAPSHOTS").as_deref() == Ok("1") {
        std::fs::create_dir_all(reference.parent().unwrap()).map_err(|e| e.to_string())?;
        actual.save(&reference).map_err(|e| e.to_string())?;
        return Ok(());
    }
    let write_new = |diff: Option<&RgbaImage>| -> String {
        let _ = std::fs::create_dir_all(&out_dir);
        let new = out_dir.join(format!("{name}.new.png"));
        let _ = actual.save(&new);
        let mut msg = format!("new image at {}", new.display());
        if let Some(d) = diff {
            let p = out_dir.join(format!("{name}.diff.png"));
            let _ = d.save(&p);
            msg += &format!(", diff at {}", p.display());
        }
        msg
    };
    let expected = match image::open(&reference) {
        Ok(img) => img.to_rgba8(),
        Err(e) => {
            return Err(format!(
                "no usable reference {} ({e}); {}. Run with UPDATE_SNAPSHOTS=1 to create it",
                reference.display(),
                write_new(None)
            ));
        }
    };
    if expected.dimensions() != actual.dimensions() {
        return Err(format!(
            "size {:?} differs from the reference's {:?}; {}",
            actual.dimensions(),
            expected.dimensions(),
            write_new(None)
        ));
    }
    let (n, diff) = diff_images(actual, &expected);
    let total = (actual.width() * actual.height()) as f64;
    if n as f64 > MAX_DIFFERING_FRACTION * total {
        return Err(format!(
            "{n} of {total} pixels differ by more than {CHANNEL_TOLERANCE} (allowed {:.0}); {}",
            MAX_DIFFERING_FRACTION * total,
            write_new(Some(&diff))
        ));
    }
    Ok(())
}
