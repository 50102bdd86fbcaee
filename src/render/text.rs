//! Labels with glyphon, from DejaVu Sans embedded in the binary (no system font lookup, so the
//! output is the same everywhere).

use std::collections::HashMap;

use glam::Mat4;
use glyphon::{
    Attrs, Buffer, Cache, Color as GlyphColor, Family, FontSystem, Metrics, Resolution, Shaping,
    SwashCache, TextArea, TextAtlas, TextBounds, TextRenderer, Viewport,
};

use super::RenderError;
use crate::figure::{Frame, Typeface};

pub(crate) struct Labels {
    font_system: FontSystem,
    swash_cache: SwashCache,
    viewport: Viewport,
    atlas: TextAtlas,
    renderer: TextRenderer,
    /// Shaped text by (string, size in 1/64 px, face).
    buffers: HashMap<(String, u32, Typeface), Buffer>,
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
        for face in crate::figure::Typeface::ALL {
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
        let renderer = TextRenderer::new(&mut atlas, device, multisample, Some(depth));
        Self {
            font_system,
            swash_cache: SwashCache::new(),
            viewport,
            atlas,
            renderer,
            buffers: HashMap::new(),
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
        let scale = height as f32 / 720.0;
        self.viewport.update(queue, Resolution { width, height });
        // Shaped text is kept between frames; text that changes every frame (captions) must
        // not grow the cache without bound.
        if self.buffers.len() > 512 {
            self.buffers.clear();
        }
        let mut placed = Vec::with_capacity(frame.labels.len() + frame.captions.len());
        for caption in &frame.captions {
            let size = super::caption_size(caption, height);
            let key = self.shape(&caption.text, size, frame.typeface);
            placed.push((
                key,
                (caption.position[0] * scale).round(),
                (caption.position[1] * scale).round(),
                caption.color.to_rgba8(),
            ));
        }
        for label in &frame.labels {
            let Some((centre, size)) = super::label_placement(label, view_proj, width, height)
            else {
                continue;
            };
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
            // The halo: the glyphs in the background colour, shifted eight ways, beneath.
            if let Some(halo) = frame.label_halo {
                let r = (crate::figure::HALO_RADIUS * scale).max(1.0);
                for k in 0..8 {
                    let (dy, dx) = (k as f32 * std::f32::consts::FRAC_PI_4).sin_cos();
                    placed.push((key.clone(), left + r * dx, top + r * dy, halo.to_rgba8()));
                }
            }
            placed.push((key, left, top, label.color.to_rgba8()));
        }
        for (key, left, top, _) in &placed {
            // The layout's lines, and a font size round them for glyphs that reach past
            // their advance or line (accents, primes, italic overhang).
            let buffer = &self.buffers[key];
            let size = buffer.metrics().font_size;
            let line_height = buffer.metrics().line_height;
            let (mut text_width, mut lines) = (0.0f32, 0);
            for run in buffer.layout_runs() {
                text_width = text_width.max(run.line_w);
                lines += 1;
            }
            let corner = glam::Vec2::new(*left, *top);
            let extent = glam::Vec2::new(text_width, lines.max(1) as f32 * line_height);
            bounds.add_box(corner - size, corner + extent + size);
        }
        let areas = placed
            .iter()
            .map(|(key, left, top, [r, g, b, a])| TextArea {
                buffer: &self.buffers[key],
                left: *left,
                top: *top,
                scale: 1.0,
                bounds: TextBounds {
                    left: 0,
                    top: 0,
                    right: width as i32,
                    bottom: height as i32,
                },
                default_color: GlyphColor::rgba(*r, *g, *b, *a),
                custom_glyphs: &[],
            });
        self.renderer
            .prepare(
                device,
                queue,
                &mut self.font_system,
                &mut self.atlas,
                &self.viewport,
                areas,
                &mut self.swash_cache,
            )
            .map_err(|e| RenderError::Text(e.to_string()))
    }

    /// Shapes `text` at `size` pixels (once; kept for later frames) and returns its key.
    fn shape(&mut self, text: &str, size: f32, face: Typeface) -> (String, u32, Typeface) {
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
