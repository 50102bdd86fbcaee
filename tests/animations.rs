//! Animations people embed, decoded after they are written: APNG and GIF (frame counts,
//! delays, loops, transparency), MP4 (parsed, its H.264 decoded, with ffmpeg absent from
//! PATH), WebM and MOV through ffmpeg where it is installed; routing by extension; standard
//! output; sidecars; byte-identical reruns.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::{rotviz, scratch};

/// Runs rotviz with a PATH that has no ffmpeg (the adapters need nothing from PATH).
fn rotviz_without_ffmpeg(args: &[&str]) -> (i32, Vec<u8>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rotviz"))
        .args(args)
        .env("PATH", "/nonexistent")
        .env_remove("ROTVIZ_FFMPEG")
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        out.stdout,
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The Euler sweep, small and short: 4 s at 5 fps = 21 frames, held 1 s at the end.
fn sweep(out: &Path, extra: &[&str]) -> (i32, String) {
    let mut args = vec![
        "render",
        "--preset",
        "euler-sweep",
        "--fps",
        "5",
        "--size",
        "160x90",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let (code, _, stderr) = rotviz_without_ffmpeg(&args);
    (code, stderr)
}

fn sidecar(path: &Path) -> serde_json::Value {
    let mut name = path.file_name().unwrap().to_os_string();
    name.push(".json");
    serde_json::from_str(&std::fs::read_to_string(path.with_file_name(name)).unwrap()).unwrap()
}

fn still(dir: &Path, t: &str) -> image::RgbaImage {
    let path = dir.join(format!("still-{t}.png"));
    let (code, _, stderr) = rotviz(&[
        "render",
        "--preset",
        "euler-sweep",
        "--still",
        t,
        "--size",
        "160x90",
        "--quiet",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    image::open(&path).unwrap().to_rgba8()
}

/// A lossy frame (palette, H.264) looks like the still at t = 0: FLIP mean under `limit`.
fn assert_near_still(dir: &Path, frame: &image::RgbaImage, limit: f64) {
    let tolerance = rotviz_diff::Tolerance::default();
    let m = rotviz_diff::compare(&still(dir, "0"), frame, &tolerance).metrics;
    assert!(m.flip_mean < limit, "FLIP mean {}", m.flip_mean);
}

#[test]
fn apng_has_every_frame_with_exact_delays() {
    let dir = scratch("apng");
    let path = dir.join("sweep.apng");
    let (code, stderr) = sweep(&path, &[]);
    assert_eq!(code, 0, "{stderr}");
    let bytes = std::fs::read(&path).unwrap();
    let mut decoder = png::Decoder::new(std::io::Cursor::new(&bytes))
        .read_info()
        .unwrap();
    let animation = decoder.info().animation_control.unwrap();
    assert_eq!(animation.num_frames, 21, "0 to 4 s at 5 fps, both ends");
    assert_eq!(animation.num_plays, 0, "loops forever");
    let mut buffer = vec![0; decoder.output_buffer_size().unwrap()];
    let mut delays = Vec::new();
    let mut first = None;
    let mut last = None;
    for k in 0..21 {
        decoder.next_frame(&mut buffer).unwrap();
        let control = decoder.info().frame_control.unwrap();
        delays.push((control.delay_num, control.delay_den));
        let frame = image::RgbaImage::from_raw(160, 90, buffer.clone()).unwrap();
        if k == 0 {
            first = Some(frame);
        } else if k == 20 {
            last = Some(frame);
        }
    }
    assert!(delays[..20].iter().all(|&d| d == (1, 5)), "{delays:?}");
    assert_eq!(
        delays[20],
        (6, 5),
        "the last frame shows 1/5 s + the 1 s hold"
    );
    // Lossless: the first frame is the still at t = 0 and the last the PNG sequence's last
    // frame, pixel for pixel. (A sequence's labels remember the frame before, so its last frame
    // may place a label where a still at t = 4, laid out on its own, would not.)
    assert!(first.unwrap() == still(&dir, "0"));
    let frames = dir.join("frames");
    let (code, stderr) = sweep(&frames, &[]);
    assert_eq!(code, 0, "{stderr}");
    let last_png = image::open(frames.join("frame_00020.png"))
        .unwrap()
        .to_rgba8();
    assert!(last.unwrap() == last_png);
    let side = sidecar(&path);
    assert_eq!(side["format"], "apng");
    assert_eq!(side["frame_count"], 21);
    assert_eq!(side["frame_times"][20], 4.0);
    assert_eq!(side["bytes"], bytes.len());
    assert_eq!(
        side["sha256"],
        rotviz_output::sequence::sha256_hex(&bytes).as_str()
    );
    // A rerun is byte-identical; --loop and --hold are honoured.
    let again = dir.join("again.apng");
    assert_eq!(sweep(&again, &[]).0, 0);
    assert!(std::fs::read(&again).unwrap() == bytes);
    let twice = dir.join("twice.apng");
    assert_eq!(sweep(&twice, &["--loop", "2", "--hold", "0"]).0, 0);
    let decoder = png::Decoder::new(std::io::Cursor::new(std::fs::read(&twice).unwrap()))
        .read_info()
        .unwrap();
    assert_eq!(decoder.info().animation_control.unwrap().num_plays, 2);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Each frame's delay (cs), its rectangle's size and the whole image shown after it, composed as a viewer does: a
/// frame's rectangle drawn over what the frame before left (its transparent pixels let it
/// through), then disposed of as the frame says.
fn gif_frames(mut decoder: gif::Decoder<impl std::io::Read>) -> GifFrames {
    let (w, h) = (decoder.width() as u32, decoder.height() as u32);
    let mut canvas = image::RgbaImage::new(w, h);
    let (mut delays, mut sizes, mut shown) = (Vec::new(), Vec::new(), Vec::new());
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        sizes.push((frame.width, frame.height));
        let (left, top) = (frame.left as u32, frame.top as u32);
        let rect = image::RgbaImage::from_raw(
            frame.width as u32,
            frame.height as u32,
            frame.buffer.to_vec(),
        )
        .unwrap();
        for (x, y, pixel) in rect.enumerate_pixels() {
            if pixel[3] != 0 {
                canvas.put_pixel(left + x, top + y, *pixel);
            }
        }
        delays.push(frame.delay);
        shown.push(canvas.clone());
        match frame.dispose {
            gif::DisposalMethod::Keep | gif::DisposalMethod::Any => {}
            gif::DisposalMethod::Background => {
                for (x, y) in
                    (0..rect.width()).flat_map(|x| (0..rect.height()).map(move |y| (x, y)))
                {
                    canvas.put_pixel(left + x, top + y, image::Rgba([0; 4]));
                }
            }
            gif::DisposalMethod::Previous => panic!("rotviz writes no Previous disposal"),
        }
    }
    (delays, sizes, shown)
}

type GifFrames = (Vec<u16>, Vec<(u16, u16)>, Vec<image::RgbaImage>);

#[test]
fn gif_has_every_frame_its_timing_and_transparency() {
    let dir = scratch("gif");
    let path = dir.join("sweep.gif");
    let (code, stderr) = sweep(&path, &[]);
    assert_eq!(code, 0, "{stderr}");
    let bytes = std::fs::read(&path).unwrap();
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let decoder = options.read_info(std::io::Cursor::new(&bytes)).unwrap();
    assert_eq!(decoder.repeat(), gif::Repeat::Infinite);
    let (delays, sizes, frames) = gif_frames(decoder);
    assert_eq!(frames.len(), 21);
    assert_eq!(sizes[0], (160, 90));
    assert!(
        sizes.iter().any(|&(w, h)| w < 160 || h < 90),
        "later frames hold what changed"
    );
    // 20 cs a frame (5 fps), the last 20 + 100 (hold): 5 s in all, to the hundredth.
    assert!(delays[..20].iter().all(|&d| d == 20), "{delays:?}");
    assert_eq!(delays[20], 120);
    // Each frame as a viewer shows it is the PNG sequence's frame to the diff's default
    // tolerance: the palette keeps the figure, and frames drawn over the one before (only
    // what changed) add up to the whole.
    let sequence = dir.join("frames");
    assert_eq!(sweep(&sequence, &[]).0, 0);
    let tolerance = rotviz_diff::Tolerance::default();
    for (k, shown) in frames.iter().enumerate() {
        let png = image::open(sequence.join(format!("frame_{k:05}.png")))
            .unwrap()
            .to_rgba8();
        let m = rotviz_diff::compare(&png, shown, &tolerance).metrics;
        assert!(m.passed && m.flip_mean < 0.005, "frame {k}: {m:?}");
    }
    assert_eq!(sweep(&dir.join("again.gif"), &[]).0, 0);
    assert!(std::fs::read(dir.join("again.gif")).unwrap() == bytes);
    // A transparent background stays transparent.
    let scene = dir.join("clear.toml");
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/euler-sweep.toml"),
    )
    .unwrap();
    std::fs::write(
        &scene,
        // Its `[figure]` table comes last: keys added at the end belong to it.
        format!("{text}\nbackground = \"transparent\"\n"),
    )
    .unwrap();
    let clear = dir.join("clear.gif");
    let (code, _, stderr) = rotviz_without_ffmpeg(&[
        "render",
        scene.to_str().unwrap(),
        "--frames",
        "3",
        "--size",
        "160x90",
        "--loop",
        "3",
        "--quiet",
        "--out",
        clear.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::fs::File::open(&clear).unwrap())
        .unwrap();
    assert_eq!(decoder.repeat(), gif::Repeat::Finite(2), "3 plays");
    let frame = decoder.read_next_frame().unwrap().unwrap();
    assert!(frame.transparent.is_some());
    assert_eq!(frame.buffer[3], 0, "the corner is transparent");
    // Frames with transparent pixels are whole, and each clears the one before (which would
    // otherwise show through).
    assert_eq!(frame.dispose, gif::DisposalMethod::Background);
    let (_, sizes, shown) = gif_frames(decoder);
    assert!(sizes.iter().all(|&size| size == (160, 90)), "{sizes:?}");
    assert!(shown.iter().all(|image| image.get_pixel(0, 0)[3] == 0));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Top-level MP4 boxes in order.
#[cfg(feature = "mp4")]
fn top_level_boxes(bytes: &[u8]) -> Vec<String> {
    let mut names = Vec::new();
    let mut at = 0usize;
    while at + 8 <= bytes.len() {
        let size = u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
        names.push(String::from_utf8_lossy(&bytes[at + 4..at + 8]).into_owned());
        if size < 8 {
            break;
        }
        at += size;
    }
    names
}

#[cfg(feature = "mp4")]
#[test]
fn mp4_is_fast_start_h264_that_decodes_without_ffmpeg() {
    let dir = scratch("mp4");
    let path = dir.join("sweep.mp4");
    let (code, stderr) = sweep(&path, &[]);
    assert_eq!(code, 0, "{stderr}");
    let bytes = std::fs::read(&path).unwrap();
    let boxes = top_level_boxes(&bytes);
    let moov = boxes.iter().position(|b| b == "moov").unwrap();
    let mdat = boxes.iter().position(|b| b == "mdat").unwrap();
    assert_eq!(boxes[0], "ftyp");
    assert!(moov < mdat, "fast start: moov before mdat ({boxes:?})");
    let size = bytes.len() as u64;
    let mut reader =
        mp4::Mp4Reader::read_header(std::io::Cursor::new(bytes.clone()), size).unwrap();
    let (&id, track) = reader.tracks().iter().next().unwrap();
    assert_eq!(track.media_type().unwrap(), mp4::MediaType::H264);
    assert_eq!((track.width(), track.height()), (160, 90));
    // 21 frames and the 1 s hold at 5 fps: 26 samples, 5.2 s.
    let samples = track.sample_count();
    assert_eq!(samples, 26);
    let sps = track.sequence_parameter_set().unwrap().to_vec();
    let pps = track.picture_parameter_set().unwrap().to_vec();
    // Decode every sample: AVCC length prefixes to Annex B start codes.
    let mut decoder = openh264::decoder::Decoder::new().unwrap();
    let annex_b = |nal: &[u8], out: &mut Vec<u8>| {
        out.extend_from_slice(&[0, 0, 0, 1]);
        out.extend_from_slice(nal);
    };
    let mut header = Vec::new();
    annex_b(&sps, &mut header);
    annex_b(&pps, &mut header);
    let mut decoded = Vec::new();
    for sample_id in 1..=samples {
        let sample = reader.read_sample(id, sample_id).unwrap().unwrap();
        let mut packet = if sample_id == 1 {
            header.clone()
        } else {
            Vec::new()
        };
        let data = &sample.bytes[..];
        let mut at = 0;
        while at + 4 <= data.len() {
            let n = u32::from_be_bytes(data[at..at + 4].try_into().unwrap()) as usize;
            annex_b(&data[at + 4..at + 4 + n], &mut packet);
            at += 4 + n;
        }
        if let Some(yuv) = decoder.decode(&packet).unwrap() {
            use openh264::formats::YUVSource;
            let (w, h) = yuv.dimensions();
            let mut rgb = vec![0; w * h * 3];
            yuv.write_rgb8(&mut rgb);
            decoded.push((w, h, rgb));
        }
    }
    assert_eq!(decoded.len(), 26, "every sample decodes to a picture");
    let (w, h, rgb) = &decoded[0];
    assert_eq!((*w, *h), (160, 90));
    let first = image::RgbaImage::from_fn(160, 90, |x, y| {
        let i = (y as usize * 160 + x as usize) * 3;
        image::Rgba([rgb[i], rgb[i + 1], rgb[i + 2], 255])
    });
    assert_near_still(&dir, &first, 0.06);
    // Deterministic, and the sidecar's hash is the file's.
    assert_eq!(sweep(&dir.join("again.mp4"), &[]).0, 0);
    assert!(std::fs::read(dir.join("again.mp4")).unwrap() == bytes);
    assert_eq!(
        sidecar(&path)["sha256"],
        rotviz_output::sequence::sha256_hex(&bytes).as_str()
    );
    // Odd sides are padded to even for 4:2:0.
    let odd = dir.join("odd.mp4");
    let (code, _, stderr) = rotviz_without_ffmpeg(&[
        "render",
        "--preset",
        "euler-sweep",
        "--frames",
        "2",
        "--size",
        "161x91",
        "--quiet",
        "--out",
        odd.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let bytes = std::fs::read(&odd).unwrap();
    let reader =
        mp4::Mp4Reader::read_header(std::io::Cursor::new(bytes.clone()), bytes.len() as u64)
            .unwrap();
    let track = reader.tracks().values().next().unwrap();
    assert_eq!((track.width(), track.height()), (162, 92));
    // ffprobe, where it is installed, agrees.
    if which("ffprobe").is_some() {
        let out = Command::new("ffprobe")
            .args(["-v", "error", "-show_streams", "-count_frames"])
            .arg(&path)
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(text.contains("codec_name=h264"), "{text}");
        assert!(text.contains("pix_fmt=yuv420p"), "{text}");
        assert!(text.contains("nb_read_frames=26"), "{text}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

fn which(name: &str) -> Option<PathBuf> {
    std::env::split_paths(&std::env::var_os("PATH")?)
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

/// WebM and MOV need ffmpeg: where it is installed (CI installs it), they are written and
/// probed; without it, the error says what to install. Either way something is checked.
#[test]
fn webm_and_mov_go_through_ffmpeg_or_say_how_to_get_it() {
    let dir = scratch("ffmpeg");
    for extension in ["webm", "mov"] {
        let path = dir.join(format!("sweep.{extension}"));
        let (code, stderr) = sweep(&path, &[]);
        assert_eq!(code, 2, "{stderr}");
        assert!(stderr.contains("apt-get install -y ffmpeg"), "{stderr}");
        assert!(!path.exists());
        // ROTVIZ_FFMPEG naming no program is said as such, not as ffmpeg missing from PATH
        // (issue 40, message 5).
        let out = Command::new(env!("CARGO_BIN_EXE_rotviz"))
            .args(["render", "--preset", "euler-sweep", "--quiet", "--out"])
            .arg(&path)
            .env("ROTVIZ_FFMPEG", "/nonexistent/ffmpeg")
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(
            stderr.contains(
                "ROTVIZ_FFMPEG names \"/nonexistent/ffmpeg\", which is not a program here"
            ) && !stderr.contains("not on PATH"),
            "{stderr}"
        );
        assert!(!path.exists());
        if which("ffmpeg").is_none() {
            println!("ffmpeg is not installed: checked only the message for .{extension}");
            continue;
        }
        let out = Command::new(env!("CARGO_BIN_EXE_rotviz"))
            .args([
                "render",
                "--preset",
                "euler-sweep",
                "--fps",
                "5",
                "--size",
                "160x90",
                "--quiet",
                "--out",
            ])
            .arg(&path)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let probe = Command::new("ffprobe")
            .args(["-v", "error", "-show_streams", "-count_frames"])
            .arg(&path)
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&probe.stdout);
        let codec = if extension == "webm" { "vp9" } else { "h264" };
        assert!(text.contains(&format!("codec_name={codec}")), "{text}");
        assert!(text.contains("nb_read_frames=26"), "{text}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_extension_chooses_and_mistakes_are_clear() {
    let dir = scratch("routing");
    let cases: [(&str, &[&str], &str); 9] = [
        ("sweep.xyz", &[], "unknown extension .xyz"),
        ("frames", &["--hold", "2"], "--hold is for animation files"),
        (
            "clip.mp4",
            &["--loop", "2"],
            "--loop is for .apng, .gif and .tex",
        ),
        ("clip.gif", &["--quality", "80"], "--quality is for .mp4"),
        ("clip.apng", &["--resume"], "--resume is for PNG sequences"),
        ("figure.png", &[], "--still"),
        ("figure.svg", &[], "--still"),
        ("clip.gif", &["--still", "1"], ".png"),
        ("-", &[], "--format"),
    ];
    for (out, extra, needle) in cases {
        let target = dir.join(out);
        let target = if out == "-" {
            PathBuf::from("-")
        } else {
            target
        };
        let (code, stderr) = sweep(&target, extra);
        assert_eq!(code, 2, "{out}: {stderr}");
        assert!(stderr.contains(needle), "{out}: {stderr}");
        assert!(!dir.join(out).exists(), "{out} was created");
    }
    // Standard output carries the same bytes as the file.
    let file = dir.join("sweep.gif");
    assert_eq!(sweep(&file, &[]).0, 0);
    let (code, stdout, stderr) = rotviz_without_ffmpeg(&[
        "render",
        "--preset",
        "euler-sweep",
        "--fps",
        "5",
        "--size",
        "160x90",
        "--quiet",
        "--out",
        "-",
        "--format",
        "gif",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout == std::fs::read(&file).unwrap());
    // --format overrides the extension.
    let odd = dir.join("clip.bin");
    assert_eq!(sweep(&odd, &["--format", "apng"]).0, 0);
    assert!(std::fs::read(&odd).unwrap().starts_with(b"\x89PNG"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Averages 2×2 blocks (a 4K image seen at 1080p).
fn half(image: &image::RgbaImage) -> image::RgbaImage {
    let (w, h) = (image.width() / 2, image.height() / 2);
    image::RgbaImage::from_fn(w, h, |x, y| {
        let mut sum = [0u32; 4];
        for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
            let p = image.get_pixel(2 * x + dx, 2 * y + dy);
            for c in 0..4 {
                sum[c] += p[c] as u32;
            }
        }
        image::Rgba(sum.map(|s| ((s + 2) / 4) as u8))
    })
}

/// --scale 2 is the same figure at twice the pixels: lines and text grow with it, so the
/// large image, averaged down, looks like the small one. A figure whose lines and text kept
/// their pixel sizes (hairlines at 4K) fails the same comparison.
#[test]
fn scale_keeps_the_figure_in_proportion() {
    let dir = scratch("scale");
    let sweep_text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/euler-sweep.toml"),
    )
    .unwrap();
    let hairlines = dir.join("hairlines.toml");
    std::fs::write(
        &hairlines,
        format!("{sweep_text}\nline_width = 0.5\nlabel_size = 11.0\n"),
    )
    .unwrap();
    let render = |name: &str, scene: &[&str], extra: &[&str]| {
        let path = dir.join(name);
        let mut args = vec!["render"];
        args.extend_from_slice(scene);
        args.extend_from_slice(&[
            "--still",
            "2.5",
            "--size",
            "640x360",
            "--quiet",
            "--out",
            path.to_str().unwrap(),
        ]);
        args.extend_from_slice(extra);
        let (code, _, stderr) = rotviz(&args);
        assert_eq!(code, 0, "{stderr}");
        image::open(&path).unwrap().to_rgba8()
    };
    let preset = ["--preset", "euler-sweep"];
    let small = render("small.png", &preset, &[]);
    let large = render("large.png", &preset, &["--scale", "2"]);
    assert_eq!(large.dimensions(), (1280, 720));
    let thin = render(
        "thin.png",
        &[hairlines.to_str().unwrap()],
        &["--scale", "2"],
    );
    let tolerance = rotviz_diff::Tolerance::default();
    let same = rotviz_diff::compare(&small, &half(&large), &tolerance).metrics;
    let hair = rotviz_diff::compare(&small, &half(&thin), &tolerance).metrics;
    println!(
        "FLIP mean, 640×360 against 1280×720 averaged down: {:.4} (hairlines: {:.4})",
        same.flip_mean, hair.flip_mean
    );
    assert!(same.flip_mean < 0.02, "{same:?}");
    assert!(hair.flip_mean > 2.0 * same.flip_mean, "{hair:?}");
    let (code, _, stderr) = rotviz(&[
        "render",
        "--preset",
        "euler-sweep",
        "--still",
        "1",
        "--scale",
        "0",
        "--out",
        dir.join("x.png").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn contact_sheets_tile_the_motion_with_captions() {
    let dir = scratch("sheet");
    let path = dir.join("sheet.png");
    let (code, _, stderr) = rotviz(&[
        "render",
        "--preset",
        "euler-sweep",
        "--sheet",
        "3x2",
        "--size",
        "320x180",
        "--quiet",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let sheet = image::open(&path).unwrap().to_rgba8();
    let gutter = rotviz::SHEET_GUTTER;
    assert_eq!(sheet.dimensions(), (3 * 320 + 2 * gutter, 2 * 180 + gutter));
    let tile = |col: u32, row: u32| {
        image::imageops::crop_imm(&sheet, col * (320 + gutter), row * (180 + gutter), 320, 180)
            .to_image()
    };
    // The last tile is the end of the motion: the still at t = 4 under its caption.
    let end = still_at(&dir, "4", "320x180");
    let last = tile(2, 1);
    let below_caption =
        |img: &image::RgbaImage| image::imageops::crop_imm(img, 0, 40, 320, 140).to_image();
    assert!(below_caption(&last) == below_caption(&end));
    // The caption is drawn: the tile's top-left differs from the plain still there.
    let corner = |img: &image::RgbaImage| image::imageops::crop_imm(img, 0, 0, 160, 16).to_image();
    assert!(corner(&last) != corner(&end));
    // Six different instants.
    for i in 0..6 {
        for j in i + 1..6 {
            assert!(
                tile(i % 3, i / 3) != tile(j % 3, j / 3),
                "tiles {i} and {j} are the same"
            );
        }
    }
    let (code, _, stderr) = rotviz(&[
        "render",
        "--preset",
        "euler-sweep",
        "--sheet",
        "40x2",
        "--out",
        dir.join("x.png").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

fn still_at(dir: &Path, t: &str, size: &str) -> image::RgbaImage {
    let path = dir.join(format!("still-{t}-{size}.png"));
    let (code, _, stderr) = rotviz(&[
        "render",
        "--preset",
        "euler-sweep",
        "--still",
        t,
        "--size",
        size,
        "--quiet",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    image::open(&path).unwrap().to_rgba8()
}

#[cfg(not(feature = "mp4"))]
#[test]
fn mp4_without_the_feature_says_how_to_get_it() {
    let dir = scratch("no-mp4");
    let (code, stderr) = sweep(&dir.join("x.mp4"), &[]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("`mp4` cargo feature"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Every preset in every format this machine can write (WebM and MOV where ffmpeg is).
#[test]
fn every_preset_renders_in_every_format() {
    let dir = scratch("matrix");
    let mut formats = vec!["apng", "gif"];
    if cfg!(feature = "mp4") {
        formats.push("mp4");
    }
    if which("ffmpeg").is_some() {
        formats.extend(["webm", "mov"]);
    }
    let magic = |format: &str, bytes: &[u8]| match format {
        "apng" => bytes.starts_with(b"\x89PNG") && bytes.windows(4).any(|w| w == b"acTL"),
        "gif" => bytes.starts_with(b"GIF89a"),
        "mp4" | "mov" => &bytes[4..8] == b"ftyp",
        _ => bytes.starts_with(&[0x1a, 0x45, 0xdf, 0xa3]),
    };
    for p in rotviz_core::scene::presets() {
        for format in &formats {
            let path = dir.join(format!("{}.{format}", p.name));
            let (code, _, stderr) = rotviz(&[
                "render",
                "--preset",
                p.name,
                "--frames",
                "4",
                "--size",
                "96x54",
                "--quiet",
                "--out",
                path.to_str().unwrap(),
            ]);
            assert_eq!(code, 0, "{} as {format}: {stderr}", p.name);
            let bytes = std::fs::read(&path).unwrap();
            assert!(magic(format, &bytes), "{} as {format}", p.name);
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
