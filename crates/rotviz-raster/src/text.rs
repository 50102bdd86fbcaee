//! Labels with glyphon, from DejaVu Sans embedded in the binary (no system font lookup, so the
//! output is the same everywhere).

use rotviz_core::figure::REFERENCE_HEIGHT;
use std::collections::HashMap;

use glam::Mat4;
use glyphon::{
    Attrs, Buffer, Cache, Color as GlyphColor, ContentType, CustomGlyph, Family, FontSystem,
    Metrics, RasterizeCustomGlyphRequest, RasterizedCustomGlyph, Resolution, Shaping, SwashCache,
    SwashContent, TextArea, TextAtlas, TextBounds, TextRenderer, Viewport,
};

use super::RenderError;
use rotviz_core::figure::{Frame, Typeface};

/// Shaped text: (string, size in 1/64 px, face).
type TextKey = (String, u32, Typeface);

pub(crate) struct Labels {
    font_system: FontSystem,
    swash_cache: SwashCache,
    viewport: Viewport,
    cache: Cache,
    format: wgpu::TextureFormat,
    multisample: wgpu::MultisampleState,
    depth: wgpu::DepthStencilState,
    atlas: TextAtlas,
    renderer: TextRenderer,
    buffers: HashMap<TextKey, Buffer>,
    /// Each label's halo is one glyph of its own (see [`Labels::halo`]), by text and radius (in
    /// 1/64 px), placed from the text's top-left corner; its id is its mask's index.
    halos: HashMap<(TextKey, u32), CustomGlyph>,
    /// Math labels are glyphs of their own too: by text, size and halo radius (1/64 px; 0 for
    /// the label itself).
    math: HashMap<(String, u32, u32), CustomGlyph>,
    /// The custom glyphs' coverage, halos and math alike; a glyph's id is its index.
    halo_masks: Vec<Vec<u8>>,
    /// Holds no text: the text area that carries a halo's glyph.
    empty: Buffer,
    /// Draws halos as eight shifted copies of the text instead (as the halo glyph stands
    /// for), to compare with in a test.
    pub(crate) halo_copies: bool,
}

impl Labels {
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        format: wgpu::TextureFormat,
        depth_format: wgpu::TextureFormat,
        samples: u32,
    ) -> Self {
        let mut db = glyphon::fontdb::Database::new();
        for face in rotviz_core::figure::Typeface::ALL {
            db.load_font_data(face.data().to_vec());
        }
        let font_system = FontSystem::new_with_locale_and_db("en-US".into(), db);
        let cache = Cache::new(device);
        let viewport = Viewport::new(device, &cache);
        let mut atlas = TextAtlas::new(device, queue, &cache, format);
        let multisample = wgpu::MultisampleState {
            count: samples,
            ..Default::default()
        };
        // Labels are drawn over everything, in the same pass as the depth-tested geometry.
        let depth = wgpu::DepthStencilState {
            format: depth_format,
            depth_write_enabled: Some(false),
            depth_compare: Some(wgpu::CompareFunction::Always),
            stencil: Default::default(),
            bias: Default::default(),
        };
        let renderer = TextRenderer::new(&mut atlas, device, multisample, Some(depth.clone()));
        Self {
            font_system,
            swash_cache: SwashCache::new(),
            viewport,
            cache,
            format,
            multisample,
            depth,
            atlas,
            renderer,
            buffers: HashMap::new(),
            halos: HashMap::new(),
            math: HashMap::new(),
            halo_masks: Vec::new(),
            empty: Buffer::new_empty(Metrics::new(1.0, 1.0)),
            halo_copies: false,
        }
    }

    /// Lays out the frame's labels and captions for a `width`×`height` image (drawn whole, or
    /// the part of it that the target holds, by the pass's viewport), adding the pixels they
    /// may cover to `bounds`.
    #[allow(clippy::too_many_arguments)]
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        frame: &Frame,
        view_proj: Mat4,
        width: u32,
        height: u32,
        bounds: &mut super::PixelBounds,
    ) -> Result<(), RenderError> {
        let scale = height as f32 / REFERENCE_HEIGHT;
        self.viewport.update(queue, Resolution { width, height });
        self.trim_caches(device, queue);
        let mut placed = Vec::with_capacity(2 * frame.labels.len() + frame.captions.len());
        for caption in &frame.captions {
            let size = rotviz_core::figure::caption_size(caption, height);
            let key = self.shape(&caption.text, size, frame.typeface);
            placed.push(Placed {
                what: What::Text(key),
                left: (caption.position[0] * scale).round(),
                top: (caption.position[1] * scale).round(),
                color: caption.color.to_rgba8(),
            });
        }
        for label in &frame.labels {
            self.place_label(label, frame, view_proj, [width, height], &mut placed);
        }
        add_bounds(&self.buffers, &placed, bounds);
        let areas = placed.iter().map(|text| {
            let [r, g, b, a] = text.color;
            let (buffer, custom_glyphs) = match &text.what {
                What::Glyph(glyph) => (&self.empty, std::slice::from_ref(glyph)),
                What::Text(key) => (&self.buffers[key], &[][..]),
            };
            TextArea {
                buffer,
                left: text.left,
                top: text.top,
                scale: 1.0,
                bounds: TextBounds {
                    left: 0,
                    top: 0,
                    right: width as i32,
                    bottom: height as i32,
                },
                default_color: GlyphColor::rgba(r, g, b, a),
                custom_glyphs,
            }
        });
        let masks = &self.halo_masks;
        self.renderer
            .prepare_with_custom(
                device,
                queue,
                &mut self.font_system,
                &mut self.atlas,
                &self.viewport,
                areas,
                &mut self.swash_cache,
                |request: RasterizeCustomGlyphRequest| {
                    Some(RasterizedCustomGlyph {
                        data: masks.get(usize::from(request.id))?.clone(),
                        content_type: ContentType::Mask,
                    })
                },
            )
            .map_err(|e| RenderError::Text(e.to_string()))
    }

    /// Shaped text is kept between frames; text that changes every frame (captions) must not
    /// grow the cache without bound. Halo glyph ids are never reused while the atlas may still
    /// hold the old glyph: when they run out (or too many labels have come and gone), the atlas
    /// starts afresh.
    fn trim_caches(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) {
        if self.buffers.len() > 512 {
            self.buffers.clear();
        }
        if self.halos.len() + self.math.len() > 512
            || self.halo_masks.len() >= usize::from(u16::MAX)
        {
            self.atlas = TextAtlas::new(device, queue, &self.cache, self.format);
            self.renderer = TextRenderer::new(
                &mut self.atlas,
                device,
                self.multisample,
                Some(self.depth.clone()),
            );
            self.halos.clear();
            self.math.clear();
            self.halo_masks.clear();
        }
    }

    /// A label's text (or math outlines) and its halo beneath, centred where the layout put it
    /// on an image of `size` pixels.
    fn place_label(
        &mut self,
        label: &rotviz_core::figure::Label,
        frame: &Frame,
        view_proj: Mat4,
        [width, height]: [u32; 2],
        placed: &mut Vec<Placed>,
    ) {
        let scale = height as f32 / REFERENCE_HEIGHT;
        let Some((centre, size)) =
            rotviz_core::figure::label_placement(label, view_proj, width, height)
        else {
            return;
        };
        if let Some(Ok(math)) = rotviz_core::figure::math_text(&label.text) {
            // Drawn as its outlines, from the baseline's rounded start (the SVG's too).
            let origin = math.origin(centre, size);
            if let Some(halo) = frame.label_halo {
                let r = (rotviz_core::figure::HALO_RADIUS * scale).max(1.0);
                let glyph = self.math_glyph(&label.text, &math, size, r);
                placed.push(Placed {
                    what: What::Glyph(glyph),
                    left: origin.x,
                    top: origin.y,
                    color: halo.to_rgba8(),
                });
            }
            let glyph = self.math_glyph(&label.text, &math, size, 0.0);
            placed.push(Placed {
                what: What::Glyph(glyph),
                left: origin.x,
                top: origin.y,
                color: label.color.to_rgba8(),
            });
            return;
        }
        let key = self.shape(&label.text, size, frame.typeface);
        let (x, y) = (centre.x, centre.y);
        // Centre the text on the point; glyphon wants its top-left corner.
        let buffer = &self.buffers[&key];
        let text_width = buffer
            .layout_runs()
            .map(|run| run.line_w)
            .fold(0.0f32, f32::max);
        let line_height = buffer.metrics().line_height;
        let (left, top) = (
            (x - 0.5 * text_width).round(),
            (y - 0.5 * line_height).round(),
        );
        // The halo, in the background colour, beneath.
        if let Some(halo) = frame.label_halo {
            let r = (rotviz_core::figure::HALO_RADIUS * scale).max(1.0);
            if self.halo_copies {
                for k in 0..8 {
                    let (dy, dx) = (k as f32 * std::f32::consts::FRAC_PI_4).sin_cos();
                    placed.push(Placed {
                        what: What::Text(key.clone()),
                        left: left + r * dx,
                        top: top + r * dy,
                        color: halo.to_rgba8(),
                    });
                }
            } else {
                let glyph = self.halo(&key, r);
                placed.push(Placed {
                    what: What::Glyph(glyph),
                    left,
                    top,
                    color: halo.to_rgba8(),
                });
            }
        }
        placed.push(Placed {
            what: What::Text(key),
            left,
            top,
            color: label.color.to_rgba8(),
        });
    }

    /// The halo of radius `r` pixels round the shaped text `key`, as one glyph (made once;
    /// kept): the coverage of the text drawn eight times, shifted by `r` in the eight
    /// directions, combined as the eight copies blended one over another would cover
    /// (1 − Π(1 − cᵢ)). The halo then costs one quad per label instead of eight per letter,
    /// which software adapters pay for pixel by pixel.
    fn halo(&mut self, key: &TextKey, r: f32) -> CustomGlyph {
        let halo_key = (key.clone(), (r * 64.0).round() as u32);
        if let Some(halo) = self.halos.get(&halo_key) {
            return *halo;
        }
        // The glyphs' coverage as glyphon places them for a text at (left + r·cos, top + r·sin),
        // worked out from a whole-pixel corner far enough from 0 that truncation towards zero
        // (glyphon's vertical hinting) rounds down, as it does for a label on the image.
        const CORNER: f32 = 1024.0;
        let buffer = &self.buffers[key];
        let mut images = Vec::new();
        for k in 0..8 {
            let (dy, dx) = (k as f32 * std::f32::consts::FRAC_PI_4).sin_cos();
            for run in buffer.layout_runs() {
                for glyph in run.glyphs {
                    let physical = glyph.physical((CORNER + r * dx, CORNER + r * dy), 1.0);
                    let image = self
                        .swash_cache
                        .get_image(&mut self.font_system, physical.cache_key);
                    let Some(image) = image else { continue };
                    let p = image.placement;
                    let x = physical.x + p.left;
                    let y = run.line_y.round() as i32 + physical.y - p.top;
                    let coverage: Vec<u8> = match image.content {
                        SwashContent::Mask => image.data.clone(),
                        // Colour glyphs (none in the embedded faces): their alpha.
                        SwashContent::Color => image.data.chunks(4).map(|px| px[3]).collect(),
                        SwashContent::SubpixelMask => continue,
                    };
                    images.push((x, y, p.width as i32, p.height as i32, coverage));
                }
            }
        }
        // The rectangle the copies cover (empty for a text of spaces).
        let (x0, y0, x1, y1) = images
            .iter()
            .map(|(x, y, w, h, _)| (*x, *y, x + w, y + h))
            .reduce(|a, b| (a.0.min(b.0), a.1.min(b.1), a.2.max(b.2), a.3.max(b.3)))
            .unwrap_or((CORNER as i32, CORNER as i32, CORNER as i32, CORNER as i32));
        let (width, height) = (x1 - x0, y1 - y0);
        // What each copy leaves of what is beneath, multiplied.
        let mut kept = vec![1.0f32; (width * height) as usize];
        for (x, y, w, _, coverage) in &images {
            for (row, line) in coverage.chunks_exact((*w).max(1) as usize).enumerate() {
                let start = ((y - y0 + row as i32) * width + (x - x0)) as usize;
                for (kept, c) in kept[start..start + *w as usize].iter_mut().zip(line) {
                    *kept *= 1.0 - f32::from(*c) / 255.0;
                }
            }
        }
        let mask = kept
            .iter()
            .map(|kept| ((1.0 - kept) * 255.0).round() as u8)
            .collect();
        let halo = CustomGlyph {
            id: self.halo_masks.len() as u16,
            left: (x0 - CORNER as i32) as f32,
            top: (y0 - CORNER as i32) as f32,
            width: width as f32,
            height: height as f32,
            // The text area's colour: the background's.
            color: None,
            snap_to_physical_pixel: true,
            metadata: 0,
        };
        self.halo_masks.push(mask);
        self.halos.insert(halo_key, halo);
        halo
    }

    /// A math label at `size` pixels as one glyph placed from its baseline's start (made once;
    /// kept): its outlines filled, or with `r` > 0 its halo — the outlines filled and stroked
    /// `2r` wide with round joins, the band a shifted copy would sweep.
    fn math_glyph(
        &mut self,
        text: &str,
        math: &rotviz_core::figure::MathText,
        size: f32,
        r: f32,
    ) -> CustomGlyph {
        let key = (
            text.to_string(),
            (size * 64.0).round() as u32,
            (r * 64.0).round() as u32,
        );
        if let Some(glyph) = self.math.get(&key) {
            return *glyph;
        }
        let commands = math_commands(math, size);
        // The stroke's bounds hold the fill's: both are drawn into the same rectangle.
        let mut stroke = zeno::Stroke::new(2.0 * r.max(0.5));
        stroke.join(zeno::Join::Round);
        let (outline, placement) = zeno::Mask::new(&commands).style(stroke).render();
        let (fill, _) = zeno::Mask::new(&commands)
            .size(placement.width, placement.height)
            .offset(zeno::Vector::new(
                -placement.left as f32,
                -placement.top as f32,
            ))
            .render();
        let mask = if r > 0.0 {
            fill.iter().zip(&outline).map(|(f, o)| *f.max(o)).collect()
        } else {
            fill
        };
        let glyph = CustomGlyph {
            id: self.halo_masks.len() as u16,
            left: placement.left as f32,
            top: placement.top as f32,
            width: placement.width as f32,
            height: placement.height as f32,
            color: None,
            snap_to_physical_pixel: true,
            metadata: 0,
        };
        self.halo_masks.push(mask);
        self.math.insert(key, glyph);
        glyph
    }

    /// Shapes `text` at `size` pixels (once; kept for later frames) and returns its key.
    fn shape(&mut self, text: &str, size: f32, face: Typeface) -> TextKey {
        let key = (text.to_string(), (size * 64.0).round() as u32, face);
        if !self.buffers.contains_key(&key) {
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

    pub fn render(&self, pass: &mut wgpu::RenderPass<'_>) -> Result<(), RenderError> {
        self.renderer
            .render(&self.atlas, &self.viewport, pass)
            .map_err(|e| RenderError::Text(e.to_string()))
    }
}

/// A text to draw at its top-left corner, or a glyph of ours (a halo, a math label) placed
/// from that corner.
struct Placed {
    what: What,
    left: f32,
    top: f32,
    color: [u8; 4],
}

enum What {
    Text(TextKey),
    Glyph(CustomGlyph),
}

/// A math label's outline in pixels from its baseline's start, as `zeno` takes it.
fn math_commands(math: &rotviz_core::figure::MathText, size: f32) -> Vec<zeno::Command> {
    use rotviz_core::figure::PathOp;
    let p = |v: glam::Vec2| zeno::Point::new(v.x * size, v.y * size);
    math.outline
        .iter()
        .map(|op| match *op {
            PathOp::Move(a) => zeno::Command::MoveTo(p(a)),
            PathOp::Line(a) => zeno::Command::LineTo(p(a)),
            PathOp::Quad(c, a) => zeno::Command::QuadTo(p(c), p(a)),
            PathOp::Cubic(c1, c2, a) => zeno::Command::CurveTo(p(c1), p(c2), p(a)),
            PathOp::Close => zeno::Command::Close,
        })
        .collect()
}

/// Adds the pixels each placed text may cover to `bounds`: a text's layout lines with a font
/// size round them (for glyphs that reach past their advance or line: accents, primes,
/// italic overhang), a glyph's own box.
fn add_bounds(
    buffers: &HashMap<TextKey, Buffer>,
    placed: &[Placed],
    bounds: &mut super::PixelBounds,
) {
    for text in placed {
        let corner = glam::Vec2::new(text.left, text.top);
        match &text.what {
            What::Text(key) => {
                let buffer = &buffers[key];
                let margin = buffer.metrics().font_size;
                let line_height = buffer.metrics().line_height;
                let (mut text_width, mut lines) = (0.0f32, 0);
                for run in buffer.layout_runs() {
                    text_width = text_width.max(run.line_w);
                    lines += 1;
                }
                let extent = glam::Vec2::new(text_width, lines.max(1) as f32 * line_height);
                bounds.add_box(corner - margin, corner + extent + margin);
            }
            What::Glyph(glyph) => {
                let min = corner + glam::Vec2::new(glyph.left, glyph.top);
                let extent = glam::Vec2::new(glyph.width, glyph.height);
                bounds.add_box(min - 1.0, min + extent + 1.0);
            }
        }
    }
}
