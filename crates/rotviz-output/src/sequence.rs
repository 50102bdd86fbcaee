//! PNG sequences: frames encoded on worker threads while the next frame renders, each written
//! atomically, and a manifest (`manifest.json`) that records what was made and lets `--resume`
//! skip what is already there and intact.

use std::collections::BTreeMap;
use std::fs;
use std::io::{self, Write};
use std::path::Path;
use std::sync::mpsc;

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::{AtomicFile, write_atomically};
use rotviz_core::image::{DrawnImage, Image};

/// One frame as the manifest records it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrameRecord {
    /// The frame's file name in the folder.
    pub file: String,
    /// The frame's time, seconds.
    pub t: f64,
    /// The file's SHA-256, in hex.
    pub sha256: String,
}

/// What a render made. Rewritten as frames finish, so an interrupted run can be resumed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The rotviz that wrote the frames.
    pub rotviz_version: String,
    /// The scene's name.
    pub scene: String,
    /// Where the scene came from: a path or `preset:NAME`.
    pub scene_origin: String,
    /// The SHA-256 of the scene's text.
    pub scene_sha256: String,
    /// Frames in the whole run.
    pub frame_count: u64,
    /// Frames per second.
    pub fps: f64,
    /// Width and height, pixels.
    pub size: [u32; 2],
    /// Samples per pixel the adapter drew with.
    pub msaa: u32,
    /// The adapter that drew the frames, in words.
    pub adapter: String,
    /// The backend that drew: `vulkan`, `gl` or `cpu`.
    pub backend: String,
    /// Seconds `render --out FILE` would hold the last frame of an animation of this scene
    /// (1 for a sweep, else 0): what `assemble --out` holds unless told. Absent in manifests
    /// written before it was recorded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hold: Option<f64>,
    /// Whether every frame of the run (or the shard) is written.
    pub complete: bool,
    /// The frames written, in order.
    pub frames: Vec<FrameRecord>,
    /// The shard this manifest part describes (`--shard I/N`); absent in a whole run's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<super::Shard>,
}

impl Manifest {
    /// Whether `other` describes the same render settings (so its frames can be reused).
    pub fn same_render(&self, other: &Manifest) -> bool {
        self.scene_sha256 == other.scene_sha256
            && self.frame_count == other.frame_count
            && self.fps == other.fps
            && self.size == other.size
            && self.msaa == other.msaa
            && self.adapter == other.adapter
    }

    /// The first setting, rotviz's version included, in which `other` was rendered otherwise
    /// than this manifest: its name, this manifest's value and `other`'s.
    pub fn setting_differing_from(
        &self,
        other: &Manifest,
    ) -> Option<(&'static str, String, String)> {
        let size = |m: &Manifest| format!("{}×{}", m.size[0], m.size[1]);
        let scene = |m: &Manifest| {
            format!(
                "{} (SHA-256 {}…)",
                m.scene,
                m.scene_sha256.get(..12).unwrap_or(&m.scene_sha256)
            )
        };
        [
            ("scene", scene(self), scene(other)),
            (
                "frame count",
                self.frame_count.to_string(),
                other.frame_count.to_string(),
            ),
            ("fps", self.fps.to_string(), other.fps.to_string()),
            ("size", size(self), size(other)),
            ("msaa", self.msaa.to_string(), other.msaa.to_string()),
            ("adapter", self.adapter.clone(), other.adapter.clone()),
            (
                "rotviz version",
                self.rotviz_version.clone(),
                other.rotviz_version.clone(),
            ),
        ]
        .into_iter()
        .find(|(_, a, b)| a != b)
    }

    /// The manifest at `path`, if it is one rotviz can read.
    pub fn read(path: &Path) -> Option<Manifest> {
        serde_json::from_str(&fs::read_to_string(path).ok()?).ok()
    }

    /// Writes the manifest to `path`, atomically.
    pub fn write(&self, path: &Path) -> io::Result<()> {
        let text = serde_json::to_string_pretty(self).map_err(io::Error::other)?;
        write_atomically(path, |out| {
            out.write_all(text.as_bytes())
                .and_then(|()| out.write_all(b"\n"))
        })
    }
}

/// Removes the manifests in `dir`, other than the file `own`, that describe another render than
/// `this` (an earlier run with other frames, size or scene): they would claim frames this run
/// changes. Manifests of the same render (other shards of it) stay.
pub fn remove_other_manifests(dir: &Path, own: &str, this: &Manifest) -> io::Result<()> {
    for entry in fs::read_dir(dir)? {
        let name = entry?.file_name().to_string_lossy().into_owned();
        let is_manifest =
            name == "manifest.json" || super::Shard::of_manifest_name(&name).is_some();
        if !is_manifest || name == own {
            continue;
        }
        let path = dir.join(&name);
        if Manifest::read(&path).is_some_and(|other| other.same_render(this)) {
            continue;
        }
        match fs::remove_file(&path) {
            Err(e) if e.kind() != io::ErrorKind::NotFound => return Err(e),
            _ => {}
        }
    }
    Ok(())
}

/// The SHA-256 of `bytes`, in hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

/// Lower-case hexadecimal of a digest.
pub fn hex(digest: &[u8]) -> String {
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

/// Encodes RGBA8 as PNG, deterministically: fast deflate and the Up filter. Frames are mostly
/// flat background, where Up leaves rows of zeros that deflate well; trying every filter on
/// every row (adaptive) took twice as long for files 12 % smaller (`cargo bench --bench
/// render`).
pub fn encode_png(image: &Image) -> io::Result<Vec<u8>> {
    encode_png_at(image, None)
}

/// [`encode_png`] with the image's resolution recorded (a pHYs chunk, pixels per metre), so
/// that it prints `printed_width` points wide.
pub fn encode_png_printed(image: &Image, printed_width: f64) -> io::Result<Vec<u8>> {
    encode_png_at(image, Some(printed_width))
}

fn encode_png_at(image: &Image, printed_width: Option<f64>) -> io::Result<Vec<u8>> {
    let mut out = Vec::with_capacity(image.pixels.len() / 16);
    let mut encoder = png_encoder(&mut out, image.width, image.height);
    if let Some(points) = printed_width {
        let metres = points / 72.0 * 0.0254;
        let per_metre = (image.width as f64 / metres).round() as u32;
        encoder.set_pixel_dims(Some(png::PixelDimensions {
            xppu: per_metre,
            yppu: per_metre,
            unit: png::Unit::Meter,
        }));
    }
    let mut writer = encoder.write_header().map_err(io::Error::other)?;
    writer
        .write_image_data(&image.pixels)
        .map_err(io::Error::other)?;
    writer.finish().map_err(io::Error::other)?;
    Ok(out)
}

/// A frame's PNG settings: RGBA8, fast deflate, the Up filter.
fn png_encoder(out: &mut Vec<u8>, width: u32, height: u32) -> png::Encoder<'static, &mut Vec<u8>> {
    let mut encoder = png::Encoder::new(out, width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Fast);
    encoder.set_filter(png::Filter::Up);
    encoder
}

/// The bytes [`encode_png`] makes of the whole image, made from the drawn part alone: under
/// the Up filter the background's rows and margins are zeros, so only the drawn part is
/// filtered and no whole image is assembled. A translucent background (unpremultiplied pixel
/// by pixel) and a frame drawn whole take the long way.
pub(crate) fn encode_png_drawn(image: DrawnImage) -> io::Result<Vec<u8>> {
    let part = image.drawn();
    if image.is_transparent() || part.is_full(image.width(), image.height()) {
        return encode_png(&image.into_image());
    }
    let (width, height) = (image.width() as usize, image.height() as usize);
    let (x0, y0) = (part.x as usize * 4, part.y as usize);
    let (part_bytes, part_rows) = (part.width as usize * 4, part.height as usize);
    let part_row = |y: usize| {
        (y0..y0 + part_rows)
            .contains(&y)
            .then(|| &image.drawn_rows()[(y - y0) * part_bytes..][..part_bytes])
    };
    let background = image.background();
    let blank = background.repeat(part.width as usize);
    // Each row as the Up filter leaves it, its filter type first: every byte less the one
    // above (nothing above the first row). The same rows, written one call each, that png
    // gives fdeflate, so the bytes are the same too.
    let mut line = vec![0u8; width * 4 + 1];
    let mut compressor = fdeflate::Compressor::new(io::Cursor::new(Vec::new()))?;
    for y in 0..height {
        if y == 0 {
            for px in line[1..].chunks_exact_mut(4) {
                px.copy_from_slice(&background);
            }
            if let Some(row) = part_row(0) {
                line[1 + x0..][..part_bytes].copy_from_slice(row);
            }
        } else {
            if y == 1 {
                line[1..].fill(0);
            }
            let middle = &mut line[1 + x0..][..part_bytes];
            match (part_row(y), part_row(y - 1)) {
                (None, None) => middle.fill(0),
                (now, above) => {
                    let (now, above) = (now.unwrap_or(&blank), above.unwrap_or(&blank));
                    for ((out, a), b) in middle.iter_mut().zip(now).zip(above) {
                        *out = a.wrapping_sub(*b);
                    }
                }
            }
        }
        line[0] = 2; // Up
        compressor.write_data(&line)?;
    }
    let compressed = compressor.finish()?.into_inner();
    // png stores the rows uncompressed where deflate would not shrink them; so does this,
    // by asking png.
    if compressed.len() > fdeflate::StoredOnlyCompressor::<()>::compressed_size(line.len() * height)
    {
        return encode_png(&image.into_image());
    }
    let mut out = Vec::with_capacity(compressed.len() + 128);
    let encoder = png_encoder(&mut out, image.width(), image.height());
    let mut writer = encoder.write_header().map_err(io::Error::other)?;
    writer
        .write_chunk(png::chunk::IDAT, &compressed)
        .map_err(io::Error::other)?;
    writer.finish().map_err(io::Error::other)?;
    Ok(out)
}

/// The file name of frame k in a sequence of `count`.
pub fn frame_file_name(k: u64, count: u64) -> String {
    let digits = count.saturating_sub(1).to_string().len().max(5);
    format!("frame_{k:0digits$}.png")
}

/// Writes frames handed to it on `workers` threads; collects their records.
pub struct SequenceWriter {
    sender: Option<mpsc::SyncSender<(u64, f64, String, DrawnImage)>>,
    results: mpsc::Receiver<io::Result<(u64, FrameRecord)>>,
    threads: Vec<std::thread::JoinHandle<()>>,
    pending: usize,
}

impl SequenceWriter {
    /// A writer of PNG frames into `dir`, encoding on `workers` threads.
    pub fn new(dir: &Path, workers: usize) -> Self {
        // A short queue: rendering may run ahead of encoding by a few frames, no more, so memory
        // does not grow with the frame count.
        let (sender, receiver) = mpsc::sync_channel::<(u64, f64, String, DrawnImage)>(workers * 2);
        let receiver = std::sync::Arc::new(std::sync::Mutex::new(receiver));
        let (result_sender, results) = mpsc::channel();
        let threads = (0..workers.max(1))
            .map(|_| {
                let receiver = receiver.clone();
                let results = result_sender.clone();
                let dir = dir.to_path_buf();
                // Named, so that profiles and debuggers tell the encoders from the drawing.
                let thread = std::thread::Builder::new().name("rotviz-png".into());
                let spawned = thread.spawn(move || {
                    loop {
                        let job = receiver.lock().expect("queue lock").recv();
                        let Ok((k, t, file, image)) = job else { break };
                        use rotviz_core::timings::{Stage, time};
                        let outcome =
                            time(Stage::Encode, || encode_png_drawn(image)).and_then(|png| {
                                // Atomic, not forced to disk one by one: resume checks every frame
                                // it keeps (SHA-256 or a decode), and the run syncs once at its end.
                                time(Stage::Write, || {
                                    let mut out = AtomicFile::create(&dir.join(&file))?;
                                    out.write_all(&png)?;
                                    out.commit_unsynced()
                                })?;
                                Ok((
                                    k,
                                    FrameRecord {
                                        file,
                                        t,
                                        sha256: sha256_hex(&png),
                                    },
                                ))
                            });
                        if results.send(outcome).is_err() {
                            break;
                        }
                    }
                });
                // As std::thread::spawn does when the system has no thread for it.
                spawned.expect("a PNG writer thread")
            })
            .collect();
        Self {
            sender: Some(sender),
            results,
            threads,

            pending: 0,
        }
    }

    /// Queues a frame (blocks while the queue is full).
    pub fn push(&mut self, k: u64, t: f64, file: String, image: DrawnImage) -> io::Result<()> {
        self.pending += 1;
        self.sender
            .as_ref()
            .expect("writer is open")
            .send((k, t, file, image))
            .map_err(|_| io::Error::other("the PNG writer threads stopped"))
    }

    /// Records of frames finished so far, without waiting.
    pub fn finished(&mut self) -> io::Result<Vec<(u64, FrameRecord)>> {
        let mut out = Vec::new();
        while let Ok(result) = self.results.try_recv() {
            self.pending -= 1;
            out.push(result?);
        }
        Ok(out)
    }

    /// Waits for every queued frame.
    pub fn finish(mut self) -> io::Result<Vec<(u64, FrameRecord)>> {
        self.sender = None;
        let mut out = Vec::new();
        while self.pending > 0 {
            let result = self
                .results
                .recv()
                .map_err(|_| io::Error::other("the PNG writer threads stopped"))?;
            self.pending -= 1;
            out.push(result?);
        }
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
        Ok(out)
    }
}

/// The index k of a sequence frame's file name `frame_<digits>.png`.
pub fn frame_index(name: &str) -> Option<u64> {
    let digits = name.strip_prefix("frame_")?.strip_suffix(".png")?;
    if digits.len() < 5 || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    digits.parse().ok()
}

/// Frames of an earlier run with the same settings that can be kept: those its manifest lists
/// whose SHA-256 still matches, and those it wrote after its last manifest update (a run
/// writes its manifest before its first frame and a folder holds one run's frames, so a
/// whole frame file under this run's name is this run's) that decode at the right size.
pub fn reusable_frames(
    dir: &Path,
    previous: &Manifest,
    times: &rotviz_core::scene::FrameTimes,
) -> BTreeMap<String, FrameRecord> {
    let count = times.count;
    let mut out: BTreeMap<String, FrameRecord> = previous
        .frames
        .iter()
        .filter(|r| fs::read(dir.join(&r.file)).is_ok_and(|bytes| sha256_hex(&bytes) == r.sha256))
        .map(|r| (r.file.clone(), r.clone()))
        .collect();
    let listed: std::collections::BTreeSet<&str> =
        previous.frames.iter().map(|r| r.file.as_str()).collect();
    let Ok(entries) = fs::read_dir(dir) else {
        return out;
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(k) = frame_index(&name) else {
            continue;
        };
        if k >= count || frame_file_name(k, count) != name || listed.contains(name.as_str()) {
            continue;
        }
        let Ok(bytes) = fs::read(entry.path()) else {
            continue;
        };
        let whole = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
            .is_ok_and(|img| [img.width(), img.height()] == previous.size);
        if whole {
            let record = FrameRecord {
                file: name.clone(),
                t: times.time(k),
                sha256: sha256_hex(&bytes),
            };
            out.insert(name, record);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rotviz_core::image::{DrawnPixels, PixelRect};

    /// A `width`×`height` frame of `background` with a pattern inside `inked`, as a backend
    /// would read back its part `drawn` (which holds `inked` with background round it).
    fn frame(
        size: [u32; 2],
        drawn: PixelRect,
        inked: PixelRect,
        background: [u8; 4],
    ) -> DrawnImage {
        let mut rows = Vec::new();
        for y in drawn.y..drawn.y + drawn.height {
            for x in drawn.x..drawn.x + drawn.width {
                let inside = (inked.x..inked.x + inked.width).contains(&x)
                    && (inked.y..inked.y + inked.height).contains(&y);
                let a = background[3].max(if inside { 200 } else { 0 });
                rows.extend_from_slice(&if inside {
                    [(x * 7 % 200) as u8, (y * 5 % 200) as u8, 90, a]
                } else {
                    background
                });
            }
        }
        DrawnImage::new(
            size[0],
            size[1],
            drawn,
            DrawnPixels::Copied(rows),
            background[3] < 255,
        )
    }

    /// Encoding from the drawn part gives the very bytes of encoding the whole image: parts
    /// inside the image, touching its edges or the whole of it, on opaque and translucent
    /// backgrounds.
    #[test]
    fn frames_encode_from_their_drawn_part_to_the_bytes_of_the_whole_image() {
        let rect = |x, y, width, height| PixelRect {
            x,
            y,
            width,
            height,
        };
        let mut cases = 0;
        for background in [[250, 250, 245, 255], [40, 40, 40, 102]] {
            for (size, drawn, inked) in [
                ([320, 180], rect(64, 32, 128, 96), rect(70, 40, 100, 60)),
                ([320, 180], rect(0, 0, 128, 180), rect(0, 0, 100, 170)),
                ([64, 64], rect(0, 0, 64, 64), rect(3, 3, 50, 50)),
                ([321, 181], rect(193, 117, 128, 64), rect(200, 120, 121, 61)),
            ] {
                let image = frame(size, drawn, inked, background);
                let whole = encode_png(&image.clone().into_image()).unwrap();
                assert!(
                    encode_png_drawn(image).unwrap() == whole,
                    "{size:?} {drawn:?}, background {background:?}"
                );
                cases += 1;
            }
        }
        assert_eq!(cases, 8);
    }
}
