//! `cargo bench --bench render`: the render loop at 1280×720 on the default adapter, stage by
//! stage (figure build, submit, readback), the CPU backend's two stages on the same frames, PNG
//! encoding of its frames with several filter and compression choices (time and size), and the
//! APNG, GIF and MP4 writers on them, median of 5 runs of 60 frames each. A benchmark,
//! not a test: it asserts nothing about time.

use std::hint::black_box;
use std::time::Instant;

use rotviz_core::figure::Figure;
use rotviz_core::scene::preset;
use rotviz_raster::{Backend, Image, Renderer};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

const FRAMES: usize = 60;

fn main() {
    let mut scene = preset("euler-sweep").unwrap();
    scene.output.size = [1280, 720];
    let motion = scene.build_motion().unwrap();
    let figure = Figure::new(&scene, &motion);
    let start = Instant::now();
    let mut renderer = Renderer::new(Backend::from_env().unwrap(), None).expect("an adapter");
    println!(
        "adapter {} opened in {:.1} ms",
        renderer.adapter_description(),
        start.elapsed().as_secs_f64() * 1e3
    );
    let times: Vec<f64> = (0..FRAMES)
        .map(|k| scene.duration * k as f64 / (FRAMES - 1) as f64)
        .collect();

    let (mut build, mut submit, mut collect) = (Vec::new(), Vec::new(), Vec::new());
    let mut images: Vec<Image> = Vec::new();
    for run in 0..5 {
        let (mut b, mut s, mut c) = (0.0, 0.0, 0.0);
        for &t in &times {
            let clock = Instant::now();
            let frame = figure.frame(&motion, t);
            b += clock.elapsed().as_secs_f64();
            let clock = Instant::now();
            let pending = renderer.submit(&frame, 1280, 720).unwrap();
            s += clock.elapsed().as_secs_f64();
            let clock = Instant::now();
            let image = renderer.collect(pending).unwrap();
            c += clock.elapsed().as_secs_f64();
            if run == 0 {
                images.push(image);
            } else {
                black_box(image);
            }
        }
        build.push(b);
        submit.push(s);
        collect.push(c);
    }
    let per_frame = |v: Vec<f64>| median(v) / FRAMES as f64 * 1e3;
    println!(
        "render loop, {FRAMES} frames at 1280×720 (one at a time): figure build {:.3} ms, submit {:.3} ms, readback {:.3} ms per frame",
        per_frame(build),
        per_frame(submit),
        per_frame(collect)
    );

    // The CPU backend on the same frames: the vector drawing (hidden lines cut exactly) and
    // tiny-skia's fill of it.
    let mut cpu = rotviz_cpu::Renderer::new();
    let (mut resolve, mut fill) = (Vec::new(), Vec::new());
    for _ in 0..5 {
        let (mut r, mut f) = (0.0, 0.0);
        for &t in &times {
            let frame = figure.frame(&motion, t);
            let clock = Instant::now();
            let drawing = rotviz_vector::Drawing::of_frame(&frame, 1280, 720);
            r += clock.elapsed().as_secs_f64();
            let clock = Instant::now();
            black_box(cpu.draw_drawing(&drawing, frame.background));
            f += clock.elapsed().as_secs_f64();
        }
        resolve.push(r);
        fill.push(f);
    }
    println!(
        "CPU backend, the same {FRAMES} frames: drawing resolved {:.3} ms, filled by tiny-skia {:.3} ms per frame",
        per_frame(resolve),
        per_frame(fill)
    );

    use png::{Compression, Filter};
    for (name, compression, filter) in [
        ("fast, adaptive (image crate, before)", None, None),
        (
            "fastest, no filter",
            Some(Compression::Fastest),
            Some(Filter::NoFilter),
        ),
        ("fastest, up", Some(Compression::Fastest), Some(Filter::Up)),
        (
            "fastest, sub",
            Some(Compression::Fastest),
            Some(Filter::Sub),
        ),
        ("fast, up", Some(Compression::Fast), Some(Filter::Up)),
        ("fast, sub", Some(Compression::Fast), Some(Filter::Sub)),
        (
            "fast, adaptive",
            Some(Compression::Fast),
            Some(Filter::Adaptive),
        ),
    ] {
        let mut runs = Vec::new();
        let mut bytes = 0;
        for _ in 0..5 {
            let clock = Instant::now();
            bytes = 0;
            for image in &images {
                let png = match (compression, filter) {
                    (Some(c), Some(f)) => encode_with(image, c, f),
                    _ => rotviz_output::sequence::encode_png(image).unwrap(),
                };
                bytes += png.len();
            }
            runs.push(clock.elapsed().as_secs_f64());
        }
        println!(
            "PNG {name:<38} {:.2} ms per frame, {:.0} KB per frame",
            median(runs) / FRAMES as f64 * 1e3,
            bytes as f64 / FRAMES as f64 / 1e3
        );
    }

    // The animation writers on the same frames (encoding alone, into memory): what each
    // format adds to the render loop.
    for format in [
        rotviz_output::Format::Apng,
        rotviz_output::Format::Gif,
        rotviz_output::Format::Mp4,
    ] {
        let playback = rotviz_output::Playback {
            width: 1280,
            height: 720,
            fps: 30.0,
            frame_count: FRAMES as u64,
            hold: 0.0,
            loops: None,
            quality: rotviz_output::DEFAULT_QUALITY,
            transparent: false,
        };
        let mut runs = Vec::new();
        let mut bytes = 0;
        for _ in 0..5 {
            let mut out = Vec::new();
            let clock = Instant::now();
            let mut writer =
                rotviz_output::animation::animation_writer(format, playback, Box::new(&mut out))
                    .unwrap();
            for image in &images {
                writer.push(image.clone()).unwrap();
            }
            writer.finish().unwrap();
            runs.push(clock.elapsed().as_secs_f64());
            bytes = out.len();
        }
        println!(
            "{:<5} writer {:.2} ms per frame, {:.0} KB per frame",
            format.name(),
            median(runs) / FRAMES as f64 * 1e3,
            bytes as f64 / FRAMES as f64 / 1e3
        );
    }
}

fn encode_with(image: &Image, compression: png::Compression, filter: png::Filter) -> Vec<u8> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, image.width, image.height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(compression);
    encoder.set_filter(filter);
    let mut writer = encoder.write_header().unwrap();
    writer.write_image_data(&image.pixels).unwrap();
    writer.finish().unwrap();
    out
}
