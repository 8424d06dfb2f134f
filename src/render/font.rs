//! Text: a coverage atlas of DejaVu Sans (shipped in `assets/fonts`) rasterised once with
//! ab_glyph, and a layout that turns strings into textured quads for the overlay pipeline.
//!
//! Conventions: pixel coordinates, origin top left, y down; a text's `y` is the top of its
//! line box; sizes are the font's pixel size (em height).

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};

/// The shipped font (DejaVu Sans, Bitstream Vera licence: see the file beside it).
pub const FONT_TTF: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Characters in the atlas besides printable ASCII.
const EXTRA_CHARS: &str = "φψεθπρσκλμΔΣ°±×≤≥−–·→←↑↓²³√∞∈";

/// Pixel size the atlas is rasterised at; text is drawn scaled from it.
const ATLAS_PX: f32 = 40.0;

/// One glyph's metrics in atlas pixels.
#[derive(Clone, Copy, Debug)]
struct Glyph {
    /// Horizontal advance.
    advance: f32,
    /// Offset of the bitmap's top left from the pen (baseline) position.
    offset: [f32; 2],
    /// Bitmap size.
    size: [f32; 2],
    /// Bitmap origin in the atlas (pixels).
    atlas_px: [u32; 2],
}

/// The rasterised font.
pub struct FontAtlas {
    /// Coverage, one byte per pixel, row-major, `width × height`.
    pub pixels: Vec<u8>,
    /// Atlas width.
    pub width: u32,
    /// Atlas height.
    pub height: u32,
    glyphs: std::collections::HashMap<char, Glyph>,
    ascent: f32,
    descent: f32,
    fallback: char,
}

/// Horizontal anchoring of a text at its position.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    /// `x` is the left edge.
    Left,
    /// `x` is the centre.
    Center,
    /// `x` is the right edge.
    Right,
}

/// A textured quad of one glyph (pixel rectangle and atlas uv rectangle).
#[derive(Clone, Copy, Debug)]
pub struct GlyphQuad {
    /// Top left, pixels.
    pub min_px: [f32; 2],
    /// Bottom right, pixels.
    pub max_px: [f32; 2],
    /// Atlas uv of the top left.
    pub min_uv: [f32; 2],
    /// Atlas uv of the bottom right.
    pub max_uv: [f32; 2],
}

impl FontAtlas {
    /// Rasterise the shipped font.
    pub fn new() -> Self {
        let font = FontRef::try_from_slice(FONT_TTF).expect("the shipped font parses");
        let scaled = font.as_scaled(PxScale::from(ATLAS_PX));
        let width = 1024u32;
        let mut rows: Vec<(char, ab_glyph::OutlinedGlyph)> = Vec::new();
        let mut glyphs = std::collections::HashMap::new();
        let chars = (' '..='~').chain(EXTRA_CHARS.chars());
        for ch in chars {
            let id = font.glyph_id(ch);
            let advance = scaled.h_advance(id);
            let glyph = id.with_scale_and_position(ATLAS_PX, ab_glyph::point(0.0, 0.0));
            match font.outline_glyph(glyph) {
                Some(outlined) => rows.push((ch, outlined)),
                None => {
                    glyphs.insert(
                        ch,
                        Glyph {
                            advance,
                            offset: [0.0, 0.0],
                            size: [0.0, 0.0],
                            atlas_px: [0, 0],
                        },
                    );
                }
            }
        }
        // Shelf packing; a 4×4 white block at the origin for solid fills.
        let pad = 2u32;
        let (mut x, mut y, mut shelf) = (8u32, 0u32, 8u32);
        let mut placed = Vec::new();
        for (ch, outlined) in &rows {
            let b = outlined.px_bounds();
            let w = b.width().ceil() as u32 + 1;
            let h = b.height().ceil() as u32 + 1;
            if x + w + pad > width {
                x = 0;
                y += shelf + pad;
                shelf = 0;
            }
            placed.push((*ch, x, y, w, h));
            x += w + pad;
            shelf = shelf.max(h);
        }
        let height = (y + shelf + pad).next_power_of_two().max(64);
        let mut pixels = vec![0u8; (width * height) as usize];
        for py in 0..4 {
            for px in 0..4 {
                pixels[(py * width + px) as usize] = 255;
            }
        }
        for ((ch, outlined), &(_, ax, ay, w, h)) in rows.iter().zip(&placed) {
            let b = outlined.px_bounds();
            outlined.draw(|gx, gy, c| {
                let (tx, ty) = (ax + gx, ay + gy);
                if gx < w && gy < h && tx < width && ty < height {
                    let v = (c.clamp(0.0, 1.0) * 255.0).round() as u8;
                    let slot = &mut pixels[(ty * width + tx) as usize];
                    *slot = (*slot).max(v);
                }
            });
            let id = font.glyph_id(*ch);
            glyphs.insert(
                *ch,
                Glyph {
                    advance: scaled.h_advance(id),
                    offset: [b.min.x, b.min.y],
                    size: [w as f32, h as f32],
                    atlas_px: [ax, ay],
                },
            );
        }
        Self {
            pixels,
            width,
            height,
            glyphs,
            ascent: scaled.ascent(),
            descent: scaled.descent(),
            fallback: '?',
        }
    }

    /// The uv of a fully covered texel (for solid shapes).
    pub fn white_uv(&self) -> [f32; 2] {
        [2.0 / self.width as f32, 2.0 / self.height as f32]
    }

    /// Height of a line of text at `size_px`.
    pub fn line_height(&self, size_px: f32) -> f32 {
        (self.ascent - self.descent) * size_px / ATLAS_PX
    }

    /// Width of `text` at `size_px`.
    pub fn text_width(&self, text: &str, size_px: f32) -> f32 {
        let s = size_px / ATLAS_PX;
        text.chars().map(|c| self.glyph(c).advance * s).sum()
    }

    fn glyph(&self, c: char) -> Glyph {
        self.glyphs
            .get(&c)
            .or_else(|| self.glyphs.get(&self.fallback))
            .copied()
            .expect("fallback glyph exists")
    }

    /// Quads for `text` with its line box's top at `y` and anchored at `x` by `align`.
    pub fn layout(&self, text: &str, x: f32, y: f32, size_px: f32, align: Align) -> Vec<GlyphQuad> {
        let s = size_px / ATLAS_PX;
        let width = self.text_width(text, size_px);
        let mut pen_x = match align {
            Align::Left => x,
            Align::Center => x - 0.5 * width,
            Align::Right => x - width,
        };
        let baseline = y + self.ascent * s;
        let (w, h) = (self.width as f32, self.height as f32);
        let mut quads = Vec::new();
        for c in text.chars() {
            let g = self.glyph(c);
            if g.size[0] > 0.0 {
                let min_px = [pen_x + g.offset[0] * s, baseline + g.offset[1] * s];
                quads.push(GlyphQuad {
                    min_px,
                    max_px: [min_px[0] + g.size[0] * s, min_px[1] + g.size[1] * s],
                    min_uv: [g.atlas_px[0] as f32 / w, g.atlas_px[1] as f32 / h],
                    max_uv: [
                        (g.atlas_px[0] as f32 + g.size[0]) / w,
                        (g.atlas_px[1] as f32 + g.size[1]) / h,
                    ],
                });
            }
            pen_x += g.advance * s;
        }
        quads
    }
}

impl Default for FontAtlas {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atlas_has_the_greek_the_views_use_and_widths_add_up() {
        let atlas = FontAtlas::new();
        for c in "φψεxyAB0123456789.−".chars() {
            assert!(atlas.glyphs.contains_key(&c), "missing {c}");
        }
        let w = atlas.text_width("φ (rad)", 20.0);
        let quads = atlas.layout("φ (rad)", 0.0, 0.0, 20.0, Align::Left);
        assert_eq!(quads.len(), 6, "one quad per visible glyph");
        assert!(quads.last().expect("quads").max_px[0] <= w + 2.0);
        // Some coverage was drawn, and the white block is solid.
        assert!(atlas.pixels.iter().filter(|&&p| p > 128).count() > 5000);
        assert_eq!(atlas.pixels[0], 255);
    }
}
