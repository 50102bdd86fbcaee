//! Labels and captions as the raster renderer sets them: shaped by cosmic-text from the
//! figure's embedded fonts, each line placed from its whole-pixel top-left corner, each glyph
//! swash's mask (the masks the GPU's glyph atlas holds); a label's halo the coverage of the
//! text drawn eight times, shifted its radius in the eight directions, combined as the copies
//! would blend (1 − Π(1 − cᵢ)).

use std::collections::HashMap;

use cosmic_text::{Attrs, Buffer, Family, FontSystem, Metrics, Shaping, SwashCache, SwashContent};
use rotviz_core::figure::Typeface;
use rotviz_vector::Anchor;

/// Shaped text: (string, size in 1/64 px, face).
type Key = (String, u32, Typeface);

/// Texts kept shaped before the cache starts afresh (captions that change every frame would
/// otherwise grow it without end).
const KEPT: usize = 512;

/// A coverage mask placed on the image: its top-left pixel and width.
pub(crate) struct Mask {
    pub left: i64,
    pub top: i64,
    pub width: usize,
    pub coverage: Vec<u8>,
}

pub(crate) struct Text {
    font_system: FontSystem,
    swash_cache: SwashCache,
    buffers: HashMap<Key, Buffer>,
}

impl Default for Text {
    fn default() -> Self {
        let mut db = cosmic_text::fontdb::Database::new();
        for face in Typeface::ALL {
            db.load_font_data(face.data().to_vec());
        }
        Text {
            font_system: FontSystem::new_with_locale_and_db("en-US".into(), db),
            swash_cache: SwashCache::new(),
            buffers: HashMap::new(),
        }
    }
}

/// Where a line of text goes: `x` on its `anchor`, the line's middle at `middle`.
#[derive(Clone, Copy)]
pub(crate) struct Placement {
    pub x: f32,
    pub middle: f32,
    pub size: f32,
    pub anchor: Anchor,
}

impl Text {
    fn shape(&mut self, text: &str, size: f32, face: Typeface) -> Key {
        let key = (text.to_string(), (size * 64.0).round() as u32, face);
        if !self.buffers.contains_key(&key) {
            if self.buffers.len() >= KEPT {
                self.buffers.clear();
            }
            let mut buffer = Buffer::new(&mut self.font_system, Metrics::new(size, size * 1.2));
            buffer.set_size(Some(size * 40.0), Some(size * 2.0));
            buffer.set_text(
                text,
                &Attrs::new().family(Family::Name(face.family())),
                Shaping::Advanced,
                None,
            );
            buffer.shape_until_scroll(&mut self.font_system, false);
            self.buffers.insert(key.clone(), buffer);
        }
        key
    }

    /// The line's top-left corner, whole pixels, as the raster renderer rounds it, and the
    /// box its glyphs may reach (a font size round its lines).
    pub fn corner_and_box(
        &mut self,
        text: &str,
        face: Typeface,
        at: Placement,
    ) -> ([f32; 2], [glam::Vec2; 2]) {
        let key = self.shape(text, at.size, face);
        let buffer = &self.buffers[&key];
        let (mut width, mut lines) = (0.0f32, 0);
        for run in buffer.layout_runs() {
            width = width.max(run.line_w);
            lines += 1;
        }
        let line_height = buffer.metrics().line_height;
        let left = match at.anchor {
            Anchor::Start => at.x,
            Anchor::Middle => at.x - 0.5 * width,
        };
        let corner = [left.round(), (at.middle - 0.5 * line_height).round()];
        let c = glam::Vec2::from(corner);
        let extent = glam::Vec2::new(width, lines.max(1) as f32 * line_height);
        (corner, [c - at.size, c + extent + at.size])
    }

    /// The text's coverage with its top-left corner at `corner`; with `halo` > 0, the halo's
    /// of that radius instead.
    pub fn mask(
        &mut self,
        text: &str,
        face: Typeface,
        size: f32,
        corner: [f32; 2],
        halo: f32,
    ) -> Mask {
        let key = self.shape(text, size, face);
        let buffer = &self.buffers[&key];
        let shifts: Vec<(f32, f32)> = if halo > 0.0 {
            (0..8)
                .map(|k| {
                    let (dy, dx) = (k as f32 * std::f32::consts::FRAC_PI_4).sin_cos();
                    (halo * dx, halo * dy)
                })
                .collect()
        } else {
            vec![(0.0, 0.0)]
        };
        let mut images = Vec::new();
        for (dx, dy) in shifts {
            for run in buffer.layout_runs() {
                for glyph in run.glyphs {
                    let physical = glyph.physical((corner[0] + dx, corner[1] + dy), 1.0);
                    let Some(image) = self
                        .swash_cache
                        .get_image(&mut self.font_system, physical.cache_key)
                    else {
                        continue;
                    };
                    let p = image.placement;
                    let coverage: Vec<u8> = match image.content {
                        SwashContent::Mask => image.data.clone(),
                        SwashContent::Color => image.data.chunks(4).map(|px| px[3]).collect(),
                        SwashContent::SubpixelMask => continue,
                    };
                    let x = (physical.x + p.left) as i64;
                    let y = (run.line_y.round() as i32 + physical.y - p.top) as i64;
                    images.push((x, y, p.width as i64, p.height as i64, coverage));
                }
            }
        }
        combine(&images)
    }
}

/// Glyph masks (left, top, width, height, coverage) as one: each pixel covered as the masks
/// drawn one over another in one colour would cover it.
fn combine(images: &[(i64, i64, i64, i64, Vec<u8>)]) -> Mask {
    let Some((x0, y0, x1, y1)) = images
        .iter()
        .map(|(x, y, w, h, _)| (*x, *y, x + w, y + h))
        .reduce(|a, b| (a.0.min(b.0), a.1.min(b.1), a.2.max(b.2), a.3.max(b.3)))
    else {
        return Mask {
            left: 0,
            top: 0,
            width: 0,
            coverage: Vec::new(),
        };
    };
    let (width, height) = ((x1 - x0) as usize, (y1 - y0) as usize);
    let mut kept = vec![1.0f32; width * height];
    for (x, y, w, _, coverage) in images {
        let w = *w as usize;
        if w == 0 {
            continue;
        }
        for (row, line) in coverage.chunks_exact(w).enumerate() {
            let start = (*y - y0) as usize * width + row * width + (*x - x0) as usize;
            for (kept, c) in kept[start..start + w].iter_mut().zip(line) {
                *kept *= 1.0 - f32::from(*c) / 255.0;
            }
        }
    }
    Mask {
        left: x0,
        top: y0,
        width,
        coverage: kept
            .iter()
            .map(|kept| ((1.0 - kept) * 255.0).round() as u8)
            .collect(),
    }
}
