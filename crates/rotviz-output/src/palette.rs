//! A GIF frame's palette and indices from its RGBA pixels, without a quantiser's training.
//!
//! rotviz's figures are a few flat colours and the anti-aliased blends between them, so a
//! frame's colour histogram is short (hundreds to a few thousand colours at 720p): where it has
//! at most 256 colours the palette is exact; else the palette is chosen from the histogram
//! greedily, each next entry the colour that most reduces the frame's error (pixel count ×
//! squared distance to the nearest entry so far), so the flat colours come first and the
//! blends between them after, in order of how many pixels show them. Every colour of the frame
//! is then drawn as its nearest entry. The same pixels give the same bytes on every machine:
//! nothing depends on a hash map's order or on threads.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// An indexed frame: one palette index per pixel, the palette as RGB triples, and the index
/// that stands for a fully transparent pixel (where the frame has any).
pub(crate) struct IndexedFrame {
    pub(crate) indices: Vec<u8>,
    pub(crate) palette: Vec<u8>,
    pub(crate) transparent: Option<u8>,
}

/// The histogram's key for a transparent pixel: outside the 24 bits of an RGB colour.
const TRANSPARENT: u32 = 1 << 24;

/// A colour's key: 0xRRGGBB, or [`TRANSPARENT`] for alpha 0 (GIF has one-bit transparency:
/// any other alpha is drawn opaque, as the gif crate's own quantiser does).
fn key(pixel: &[u8]) -> u32 {
    if pixel[3] == 0 {
        TRANSPARENT
    } else {
        u32::from_be_bytes([0, pixel[0], pixel[1], pixel[2]])
    }
}

/// A multiplicative hash for the 25-bit keys: the std hasher costs more than the lookups save.
#[derive(Default)]
struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        }
    }
    fn write_u32(&mut self, n: u32) {
        self.0 = u64::from(n)
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .rotate_left(29);
    }
}

type KeyMap<V> = HashMap<u32, V, BuildHasherDefault<KeyHasher>>;

/// Squared distance between two 0xRRGGBB colours, green weighted most (as the eye does).
fn distance(a: u32, b: u32) -> u32 {
    let channel = |shift: u32| {
        let d = ((a >> shift) & 0xFF) as i32 - ((b >> shift) & 0xFF) as i32;
        (d * d) as u32
    };
    3 * channel(16) + 4 * channel(8) + 2 * channel(0)
}

/// Calls `each(key, run_length)` for the runs of equal pixels in `pixels` (RGBA): flat figures
/// are long runs, so the maps below are looked up once a run rather than once a pixel.
fn runs(pixels: &[u8], mut each: impl FnMut(u32, usize)) {
    let mut current = None;
    let mut length = 0;
    for pixel in pixels.chunks_exact(4) {
        let k = key(pixel);
        if current == Some(k) {
            length += 1;
        } else {
            if let Some(c) = current {
                each(c, length);
            }
            current = Some(k);
            length = 1;
        }
    }
    if let Some(c) = current {
        each(c, length);
    }
}

/// The frame's palette and indices (see the module's comment for how the palette is chosen).
pub(crate) fn index_frame(pixels: &[u8]) -> IndexedFrame {
    let mut counts: KeyMap<u64> = KeyMap::default();
    runs(pixels, |k, n| *counts.entry(k).or_insert(0) += n as u64);
    let has_transparent = counts.remove(&TRANSPARENT).is_some();
    // Sorted, so that the choice below never depends on the map's order.
    let mut colours: Vec<(u32, u64)> = counts.into_iter().collect();
    colours.sort_unstable_by_key(|&(c, _)| c);
    let budget = 256 - usize::from(has_transparent);
    let (entries, nearest) = if colours.len() <= budget {
        let entries: Vec<u32> = colours.iter().map(|&(c, _)| c).collect();
        let nearest = (0..colours.len()).map(|i| i as u8).collect();
        (entries, nearest)
    } else {
        choose(&colours, budget)
    };
    let mut index_of: KeyMap<u8> = colours
        .iter()
        .zip(nearest)
        .map(|(&(c, _), i)| (c, i))
        .collect();
    let transparent = has_transparent.then_some(entries.len() as u8);
    if let Some(t) = transparent {
        index_of.insert(TRANSPARENT, t);
    }
    let mut indices = Vec::with_capacity(pixels.len() / 4);
    runs(pixels, |k, n| {
        let i = index_of[&k];
        indices.extend(std::iter::repeat_n(i, n));
    });
    let mut palette: Vec<u8> = entries
        .iter()
        .flat_map(|&c| [(c >> 16) as u8, (c >> 8) as u8, c as u8])
        .collect();
    if transparent.is_some() {
        palette.extend([0, 0, 0]);
    }
    IndexedFrame {
        indices,
        palette,
        transparent,
    }
}

/// At most `budget` entries chosen greedily from `colours` (sorted, with their pixel counts),
/// and each colour's nearest entry.
fn choose(colours: &[(u32, u64)], budget: usize) -> (Vec<u32>, Vec<u8>) {
    let mut error = vec![u64::MAX; colours.len()];
    let mut nearest = vec![0u8; colours.len()];
    let mut entries = Vec::with_capacity(budget);
    // The first entry is the most common colour (every error is "infinite" at the start).
    let mut next = (0..colours.len())
        .max_by_key(|&i| (colours[i].1, std::cmp::Reverse(i)))
        .expect("more colours than the budget");
    while entries.len() < budget {
        let entry = colours[next].0;
        let slot = entries.len() as u8;
        entries.push(entry);
        // Update each colour's nearest entry and find the next pick in the same pass.
        let mut best = (0u64, 0usize);
        for (i, &(c, count)) in colours.iter().enumerate() {
            let d = distance(c, entry) as u64 * count;
            if d < error[i] {
                error[i] = d;
                nearest[i] = slot;
            }
            if error[i] > best.0 {
                best = (error[i], i);
            }
        }
        if best.0 == 0 {
            break;
        }
        next = best.1;
    }
    (entries, nearest)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rgba(colours: &[[u8; 4]]) -> Vec<u8> {
        colours.iter().flatten().copied().collect()
    }

    #[test]
    fn few_colours_are_kept_exactly_and_transparency_gets_its_own_index() {
        let pixels = rgba(&[
            [10, 20, 30, 255],
            [10, 20, 30, 255],
            [0, 0, 0, 0],
            [200, 100, 0, 128],
            [10, 20, 30, 255],
        ]);
        let frame = index_frame(&pixels);
        assert_eq!(frame.transparent, Some(2));
        assert_eq!(frame.indices, [0, 0, 2, 1, 0]);
        assert_eq!(frame.palette, [10, 20, 30, 200, 100, 0, 0, 0, 0]);
    }

    #[test]
    fn many_colours_keep_the_common_ones_exact_and_the_rest_near() {
        // Two flat colours over most of the frame and a ramp of 1000 blends between them.
        let (a, b) = ([250u8, 250, 245], [20u8, 40, 160]);
        let mut pixels = Vec::new();
        for _ in 0..50_000 {
            pixels.extend([a[0], a[1], a[2], 255]);
        }
        for _ in 0..30_000 {
            pixels.extend([b[0], b[1], b[2], 255]);
        }
        for k in 0..1000u32 {
            let mix = |x: u8, y: u8| ((x as u32 * (1000 - k) + y as u32 * k) / 1000) as u8;
            pixels.extend([mix(a[0], b[0]), mix(a[1], b[1]), mix(a[2], b[2]), 255]);
        }
        let frame = index_frame(&pixels);
        assert_eq!(frame.transparent, None);
        assert_eq!(frame.palette.len(), 256 * 3);
        let colour = |i: u8| &frame.palette[3 * i as usize..3 * i as usize + 3];
        assert_eq!(colour(frame.indices[0]), a, "the commonest colour is exact");
        assert_eq!(colour(frame.indices[50_000]), b);
        // Each blend is drawn as a palette colour within a couple of levels of it.
        for (pixel, &i) in pixels.chunks_exact(4).zip(&frame.indices) {
            let worst = (0..3)
                .map(|c| (pixel[c] as i32 - colour(i)[c] as i32).abs())
                .max()
                .unwrap();
            assert!(worst <= 3, "{pixel:?} drawn as {:?}", colour(i));
        }
        // The same pixels, the same frame.
        let again = index_frame(&pixels);
        assert!(again.indices == frame.indices && again.palette == frame.palette);
    }
}
