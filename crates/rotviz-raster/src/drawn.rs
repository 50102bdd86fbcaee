//! A frame as read back: the drawn part of the image, its rows still in the mapped readback
//! buffer until the image is dropped, and the whole image made from it where one is needed.

use crate::{Image, PixelRect};

/// A frame as read back: the part of the image that was drawn; the rest is background.
#[derive(Debug, Clone)]
pub struct DrawnImage {
    pub(crate) width: u32,
    pub(crate) height: u32,
    pub(crate) drawn: PixelRect,
    /// The drawn part's rows, premultiplied.
    pub(crate) pixels: DrawnPixels,
    /// Whether the background is translucent (then the pixels must be unpremultiplied).
    pub(crate) transparent: bool,
}

impl DrawnImage {
    /// The whole image's width.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// The whole image's height.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The part of the image that was drawn; the rest is [`background`](Self::background).
    pub fn drawn(&self) -> PixelRect {
        self.drawn
    }

    /// The drawn part's rows, top to bottom, `drawn().width` pixels each, premultiplied.
    pub fn drawn_rows(&self) -> &[u8] {
        &self.pixels
    }

    /// Whether the background is translucent (then the pixels must be unpremultiplied).
    pub fn is_transparent(&self) -> bool {
        self.transparent
    }

    /// The background's pixel, as the device drew it. It is taken from the drawn part's own
    /// edge on a side that does not touch the image's border: the part reaches past what the
    /// frame draws on every side, so that edge is background (and no second conversion of
    /// the colour can disagree with the device's). Premultiplied, as drawn.
    pub fn background(&self) -> [u8; 4] {
        let row_bytes = self.drawn.width as usize * 4;
        let at = if self.drawn.x > 0 || self.drawn.y > 0 {
            0
        } else if self.drawn.x + self.drawn.width < self.width {
            row_bytes - 4
        } else {
            (self.drawn.height as usize - 1) * row_bytes
        };
        self.pixels[at..at + 4].try_into().expect("four bytes")
    }

    /// The whole image: the drawn part within the [`background`](Self::background).
    pub fn into_image(self) -> Image {
        let background = (!self.drawn.is_full(self.width, self.height)).then(|| self.background());
        let DrawnImage {
            width,
            height,
            drawn,
            pixels: part,
            transparent,
        } = self;
        let mut pixels = if let Some(background) = background {
            let row_bytes = drawn.width as usize * 4;
            let blank = background.repeat(width as usize);
            let left = drawn.x as usize * 4;
            let right = (width - drawn.x - drawn.width) as usize * 4;
            let mut pixels = Vec::with_capacity(width as usize * height as usize * 4);
            for _ in 0..drawn.y {
                pixels.extend_from_slice(&blank);
            }
            for row in part.chunks_exact(row_bytes) {
                pixels.extend_from_slice(&blank[..left]);
                pixels.extend_from_slice(row);
                pixels.extend_from_slice(&blank[..right]);
            }
            for _ in drawn.y + drawn.height..height {
                pixels.extend_from_slice(&blank);
            }
            pixels
        } else {
            part.into_vec()
        };
        if transparent {
            unpremultiply(&mut pixels);
        }
        Image {
            width,
            height,
            pixels,
        }
    }
}

/// A drawn part's rows: in the readback buffer they were copied to, or copied out of it
/// (where the buffer's rows are padded).
pub(crate) enum DrawnPixels {
    Mapped(MappedRows),
    Copied(Vec<u8>),
}

/// A mapped readback buffer's rows; dropped, the buffer goes back to its renderer, which
/// unmaps it (on its own thread, as GL needs) before using it again.
pub(crate) struct MappedRows {
    pub(crate) view: Option<wgpu::BufferView>,
    pub(crate) buffer: Option<wgpu::Buffer>,
    pub(crate) home: std::sync::mpsc::Sender<wgpu::Buffer>,
}

impl Drop for MappedRows {
    fn drop(&mut self) {
        drop(self.view.take());
        if let Some(buffer) = self.buffer.take() {
            // A renderer that is gone (or has moved on to another size) lets it drop.
            let _ = self.home.send(buffer);
        }
    }
}

impl DrawnPixels {
    /// The rows, owned.
    fn into_vec(self) -> Vec<u8> {
        match self {
            DrawnPixels::Copied(pixels) => pixels,
            DrawnPixels::Mapped(_) => self.to_vec(),
        }
    }
}

impl std::ops::Deref for DrawnPixels {
    type Target = [u8];
    fn deref(&self) -> &[u8] {
        match self {
            DrawnPixels::Mapped(rows) => rows.view.as_deref().expect("mapped until dropped"),
            DrawnPixels::Copied(pixels) => pixels,
        }
    }
}

impl Clone for DrawnPixels {
    fn clone(&self) -> Self {
        DrawnPixels::Copied(self.to_vec())
    }
}

impl std::fmt::Debug for DrawnPixels {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let kind = match self {
            DrawnPixels::Mapped(_) => "mapped",
            DrawnPixels::Copied(_) => "copied",
        };
        write!(f, "{} bytes, {kind}", self.len())
    }
}

/// Premultiplied to straight alpha, for PNG: the target holds sRGB encodings of premultiplied
/// linear values, so decode, divide by alpha and encode again.
fn unpremultiply(pixels: &mut [u8]) {
    let decode: Vec<f32> = (0..256)
        .map(|i| rotviz_core::figure::Color([i as f32 / 255.0, 0.0, 0.0, 1.0]).linear()[0])
        .collect();
    let encode = |l: f32| {
        let c = if l <= 0.003_130_8 {
            12.92 * l
        } else {
            1.055 * l.powf(1.0 / 2.4) - 0.055
        };
        (c.clamp(0.0, 1.0) * 255.0).round() as u8
    };
    for px in pixels.chunks_exact_mut(4) {
        let a = px[3];
        if a > 0 && a < 255 {
            let alpha = a as f32 / 255.0;
            for c in &mut px[..3] {
                *c = encode(decode[*c as usize] / alpha);
            }
        }
    }
}
