//! Pixels as the backends hand them on: an RGBA8 [`Image`], and a frame as read back, a
//! [`DrawnImage`] (the drawn part of the image, its rows where the backend keeps them until
//! the image is dropped). Below every backend, so that the writers of files and the image
//! comparison need no graphics API.

use crate::scene::Color;

/// An RGBA8 image, rows top to bottom, straight (not premultiplied) alpha.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Image {
    /// Pixels a row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// `width × height × 4` bytes: R, G, B, A.
    pub pixels: Vec<u8>,
}

/// A rectangle of an image, in whole pixels from the top-left.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PixelRect {
    /// The left column.
    pub x: u32,
    /// The top row.
    pub y: u32,
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
}

impl PixelRect {
    /// The whole of a `width`×`height` image.
    pub fn full(width: u32, height: u32) -> Self {
        PixelRect {
            x: 0,
            y: 0,
            width,
            height,
        }
    }

    /// Whether this is the whole of a `width`×`height` image.
    pub fn is_full(&self, width: u32, height: u32) -> bool {
        *self == Self::full(width, height)
    }
}

/// Rows a backend holds for a [`DrawnImage`] until it is dropped (a mapped readback buffer,
/// which dropping gives back to its renderer).
pub trait HeldRows: Send {
    /// The rows, top to bottom.
    fn rows(&self) -> &[u8];
}

/// A drawn part's rows: where the backend holds them, or copied out.
pub enum DrawnPixels {
    /// In the backend's keeping (rows exactly `width × 4` bytes apart).
    Held(Box<dyn HeldRows>),
    /// Copied out.
    Copied(Vec<u8>),
}

impl DrawnPixels {
    /// Whether the rows are in the backend's keeping.
    pub fn is_held(&self) -> bool {
        matches!(self, DrawnPixels::Held(_))
    }

    fn into_vec(self) -> Vec<u8> {
        match self {
            DrawnPixels::Copied(pixels) => pixels,
            DrawnPixels::Held(_) => self.to_vec(),
        }
    }
}

impl std::ops::Deref for DrawnPixels {
    type Target = [u8];
    fn deref(&self) -> &[u8] {
        match self {
            DrawnPixels::Held(rows) => rows.rows(),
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
        let kind = if self.is_held() { "held" } else { "copied" };
        write!(f, "{} bytes, {kind}", self.len())
    }
}

/// A frame as read back: the part of the image that was drawn; the rest is background.
#[derive(Debug, Clone)]
pub struct DrawnImage {
    width: u32,
    height: u32,
    drawn: PixelRect,
    pixels: DrawnPixels,
    transparent: bool,
}

impl DrawnImage {
    /// A `width`×`height` frame of which `drawn` was drawn, its rows `pixels` (premultiplied,
    /// `drawn.width × 4` bytes each); `transparent` where the background is translucent. The
    /// drawn part must reach past what the frame draws on every side that does not touch the
    /// image's border, so that its edge is background.
    pub fn new(
        width: u32,
        height: u32,
        drawn: PixelRect,
        pixels: DrawnPixels,
        transparent: bool,
    ) -> Self {
        debug_assert_eq!(
            pixels.len(),
            drawn.width as usize * drawn.height as usize * 4
        );
        Self {
            width,
            height,
            drawn,
            pixels,
            transparent,
        }
    }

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

    /// Whether the rows are still in the backend's keeping (not copied).
    pub fn is_held(&self) -> bool {
        self.pixels.is_held()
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

/// Premultiplied to straight alpha, for PNG: the target holds sRGB encodings of premultiplied
/// linear values, so decode, divide by alpha and encode again.
fn unpremultiply(pixels: &mut [u8]) {
    let decode: Vec<f32> = (0..256)
        .map(|i| Color([i as f32 / 255.0, 0.0, 0.0, 1.0]).linear()[0])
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_whole_image_is_the_drawn_part_within_its_background() {
        let background = [10, 20, 30, 255];
        let (width, height) = (7, 5);
        let drawn = PixelRect {
            x: 2,
            y: 1,
            width: 3,
            height: 3,
        };
        let mut part = background.repeat(9);
        part[4 * 4..4 * 4 + 4].copy_from_slice(&[200, 100, 50, 255]);
        let image = DrawnImage::new(width, height, drawn, DrawnPixels::Copied(part), false);
        assert_eq!(image.background(), background);
        let whole = image.into_image();
        let at = |x: usize, y: usize| &whole.pixels[(y * width as usize + x) * 4..][..4];
        assert_eq!(at(3, 2), [200, 100, 50, 255]);
        assert_eq!(at(0, 0), background);
        assert_eq!(at(6, 4), background);
        assert_eq!(whole.pixels.len(), 7 * 5 * 4);
    }
}
