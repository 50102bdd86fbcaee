//! One picture: a still, a contact sheet or a plot, drawn by the raster or the vector backend.

use crate::drawer::Renderer;
use rotviz_core::dynamics::Motion;
use rotviz_core::figure::{Figure, Frame};
use rotviz_core::scene::{FrameTimes, Scene};
use rotviz_core::timings::{Stage, time};
use rotviz_output::sequence::{encode_png, encode_png_printed, sha256_hex};
use rotviz_output::{FileManifest, Format};
use rotviz_raster::{DrawnImage, Image};

use crate::JobError;
use crate::draw::{Deadline, draw_frames, sized_figure};
use crate::plan::{Plan, Product, VectorOptions};
use crate::request::SHEET_GUTTER;

/// The part `[x, y, w, h]` of a `size` image that holds what `frame` draws, `margin` pixels at
/// 720 lines round it, in whole pixels within the image: the same for the raster and the vector
/// backends, so that a cropped PNG, SVG and PDF show one figure.
pub(crate) fn crop_rect(frame: &Frame, size: [u32; 2], margin: f32) -> [u32; 4] {
    let [width, height] = size;
    let aspect = width as f32 / height as f32;
    let Some(bounds) = rotviz_core::figure::content_bounds(frame, aspect) else {
        return [0, 0, width, height];
    };
    let px = height as f32 / rotviz_core::figure::REFERENCE_HEIGHT;
    let bounds = bounds.inflate(margin);
    let x0 = (bounds.min.x * px).floor().clamp(0.0, width as f32 - 1.0) as u32;
    let y0 = (bounds.min.y * px).floor().clamp(0.0, height as f32 - 1.0) as u32;
    let x1 = (bounds.max.x * px)
        .ceil()
        .clamp(x0 as f32 + 1.0, width as f32) as u32;
    let y1 = (bounds.max.y * px)
        .ceil()
        .clamp(y0 as f32 + 1.0, height as f32) as u32;
    [x0, y0, x1 - x0, y1 - y0]
}

/// `scene` with its labels sized so that they measure `figure.label_size_pt` points on the
/// printed still: the still (cropped, if asked) printed `--width` wide, else at 96 dpi. A
/// crop's width follows the labels a little, so the size is found by a few rounds of
/// fixed-point iteration (each changes the crop by a pixel or less).
fn labels_in_points(
    scene: &Scene,
    motion: &Motion,
    plan: &Plan,
    t: f64,
) -> Result<Scene, JobError> {
    let mut scene = scene.clone();
    let Some(points) = scene.figure.label_size_pt else {
        return Ok(scene);
    };
    let [width, height] = plan.size;
    let pixels_per_reference = height as f64 / rotviz_core::figure::REFERENCE_HEIGHT as f64;
    for _ in 0..6 {
        let part_width = match plan.crop {
            Some(margin) => {
                let frame = sized_figure(&scene, motion, plan.size)?.frame(motion, t);
                crop_rect(&frame, plan.size, margin)[2]
            }
            None => width,
        } as f64;
        let points_per_pixel = plan.print_width_pt.map_or(0.75, |w| w / part_width);
        let size = points / (points_per_pixel * pixels_per_reference);
        let settled = (size - scene.figure.label_size).abs() < 1e-6 * size;
        scene.figure.label_size = size;
        if settled || plan.crop.is_none() {
            break;
        }
    }
    Ok(scene)
}

/// The part `[x, y, w, h]` of `image`.
fn crop_image(image: &Image, [x, y, w, h]: [u32; 4]) -> Image {
    let row = image.width as usize * 4;
    let mut pixels = Vec::with_capacity(w as usize * h as usize * 4);
    for r in y as usize..(y + h) as usize {
        pixels.extend_from_slice(&image.pixels[r * row + x as usize * 4..][..w as usize * 4]);
    }
    Image {
        width: w,
        height: h,
        pixels,
    }
}

/// Renders one instant to memory.
pub(crate) fn render_image(
    scene: &Scene,
    motion: &Motion,
    renderer: &mut Renderer,
    t: f64,
    size: [u32; 2],
) -> Result<Image, JobError> {
    use rotviz_core::timings::{Stage, time};
    let figure = sized_figure(scene, motion, size)?;
    let frame = time(Stage::FigureBuild, || figure.frame(motion, t));
    let pending = time(Stage::Submit, || renderer.submit(&frame, size[0], size[1]))?;
    Ok(time(Stage::Readback, || renderer.collect(pending))?)
}

/// A contact sheet: `cols`×`rows` frames evenly spanning the motion (first and last
/// included), each `tile` pixels, row by row, each captioned with its time (and, for motions
/// given by Euler angles, φ θ ψ), with a thin gutter between tiles.
pub(crate) fn render_sheet(
    scene: &Scene,
    motion: &Motion,
    renderer: &mut Renderer,
    grid: [u32; 2],
    tile: [u32; 2],
    deadline: Option<Deadline>,
) -> Result<Image, JobError> {
    let [cols, rows] = grid;
    let figure = sized_figure(scene, motion, tile)?;
    let count = cols as u64 * rows as u64;
    let times = FrameTimes::spanning(scene.duration, count, scene.output.fps);
    let gutter = SHEET_GUTTER;
    let width = cols * tile[0] + (cols - 1) * gutter;
    let height = rows * tile[1] + (rows - 1) * gutter;
    let mut sheet = Image {
        width,
        height,
        pixels: [0xd0, 0xd0, 0xd0, 0xff].repeat(width as usize * height as usize),
    };
    let mut each = |k: u64, _t: f64, image: DrawnImage| -> Result<(), JobError> {
        let image = image.into_image();
        let (col, row) = ((k % cols as u64) as u32, (k / cols as u64) as u32);
        let (x0, y0) = (col * (tile[0] + gutter), row * (tile[1] + gutter));
        let row_bytes = tile[0] as usize * 4;
        for y in 0..tile[1] as usize {
            let from = &image.pixels[y * row_bytes..][..row_bytes];
            let at = ((y0 as usize + y) * width as usize + x0 as usize) * 4;
            sheet.pixels[at..at + row_bytes].copy_from_slice(from);
        }
        Ok(())
    };
    let mut frame_at = |_: u64, t: f64| sheet_tile(&figure, motion, t);
    draw_frames(
        renderer,
        &mut frame_at,
        &times,
        tile,
        0..count,
        deadline,
        &mut each,
    )?;
    Ok(sheet)
}

/// A contact sheet's tile at t: its own frame with its caption, drawn like any other.
fn sheet_tile(figure: &Figure, motion: &Motion, t: f64) -> Frame {
    use rotviz_core::figure::Caption;
    let mut frame = figure.frame(motion, t);
    frame.captions.push(Caption {
        text: figure.instant_caption(motion, t),
        position: [14.0, 10.0],
        color: figure.ink(),
        size: 26.0,
    });
    frame
}

/// The time series of a run as a figure of their own (`rotviz plot`), as PNG (drawn by
/// `renderer`), SVG or PDF bytes.
pub(crate) fn render_plot(
    scene: &Scene,
    motion: &Motion,
    renderer: Option<&mut Renderer>,
    series: &[rotviz_core::scene::Series],
    size: [u32; 2],
    format: Format,
    options: VectorOptions,
) -> Result<Vec<u8>, JobError> {
    let frame = Figure::sized(scene, motion, size).plot_frame(motion, series, scene.duration);
    match format {
        Format::Svg | Format::Pdf => vector_bytes(
            rotviz_vector::frame_svg(&frame, size[0], size[1]),
            format,
            options,
        ),
        _ => {
            let renderer = renderer.ok_or(JobError::NoRenderer)?;
            let image = renderer.render(&frame, size[0], size[1])?;
            rotviz_output::sequence::encode_png(&image).map_err(|source| JobError::Encode {
                format: "PNG",
                source,
            })
        }
    }
}

/// What of a still's image its file holds and how large it prints.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Page {
    /// `[x, y, w, h]` of the image (`--crop`); `None`: all of it.
    part: Option<[u32; 4]>,
    /// Points (`--width`); `None`: 96 dpi.
    printed_width: Option<f64>,
}

/// A still or a contact sheet drawn by the vector backend, as SVG or PDF bytes.
pub(crate) fn render_vector(
    scene: &Scene,
    motion: &Motion,
    product: &Product,
    size: [u32; 2],
    format: Format,
    options: VectorOptions,
    page: Page,
) -> Result<Vec<u8>, JobError> {
    let started = std::time::Instant::now();
    let figure = sized_figure(scene, motion, size)?;
    let svg = match product {
        Product::Still(t) => rotviz_vector::frame_svg_part(
            &figure.frame(motion, *t),
            size[0],
            size[1],
            page.part.unwrap_or([0, 0, size[0], size[1]]),
            page.printed_width,
        ),
        Product::Sheet([cols, rows]) => {
            let count = *cols as u64 * *rows as u64;
            let times = FrameTimes::spanning(scene.duration, count, scene.output.fps);
            let tiles: Vec<Frame> = (0..count)
                .map(|k| sheet_tile(&figure, motion, times.time(k)))
                .collect();
            rotviz_vector::sheet_svg(&tiles, *cols, size, SHEET_GUTTER)
        }
        Product::Frames { .. } | Product::Steps(_) | Product::Plot { .. } => {
            return Err(JobError::Sink(format!(
                "a .{} file holds one figure: a still or a sheet",
                format.name()
            )));
        }
    };
    let bytes = vector_bytes(svg, format, options)?;
    rotviz_core::timings::record(rotviz_core::timings::Stage::Vector, started.elapsed());
    Ok(bytes)
}

/// An SVG document as the bytes of `format`: the SVG itself (its text as outlines if asked), or
/// a PDF made from it.
fn vector_bytes(svg: String, format: Format, options: VectorOptions) -> Result<Vec<u8>, JobError> {
    Ok(match format {
        Format::Pdf => rotviz_vector::svg_to_pdf(&svg, options.text_as_paths)?,
        _ if options.text_as_paths => rotviz_vector::svg_text_to_paths(&svg)?.into_bytes(),
        _ => svg.into_bytes(),
    })
}

/// A picture (a still, a sheet, a plot) in `format`, with the facts of its frames.
/// `renderer` may be `None` for SVG and PDF.
pub(crate) fn picture_bytes(
    scene: &Scene,
    motion: &Motion,
    renderer: Option<&mut Renderer>,
    plan: &Plan,
    format: Format,
    deadline: Option<Deadline>,
) -> Result<(Vec<u8>, FileManifest), JobError> {
    let size = plan.size;
    let sized;
    let scene = match plan.product {
        Product::Still(t) if scene.figure.label_size_pt.is_some() => {
            sized = labels_in_points(scene, motion, plan, t)?;
            &sized
        }
        _ => scene,
    };
    // The crop, found once for every backend and the manifest.
    let page = Page {
        part: match (&plan.product, plan.crop) {
            (Product::Still(t), Some(margin)) => {
                let frame = sized_figure(scene, motion, size)?.frame(motion, *t);
                Some(crop_rect(&frame, size, margin))
            }
            _ => None,
        },
        printed_width: plan.print_width_pt,
    };
    let times = match plan.product {
        Product::Sheet([cols, rows]) => {
            FrameTimes::spanning(scene.duration, cols as u64 * rows as u64, scene.output.fps)
        }
        _ => FrameTimes::spanning(scene.duration, 1, scene.output.fps),
    };
    let frame_times = match plan.product {
        Product::Still(t) => vec![t],
        _ => (0..times.count).map(|k| times.time(k)).collect(),
    };
    let (bytes, adapter, backend) = if format.is_vector() {
        let bytes = match &plan.product {
            Product::Plot { series } => {
                render_plot(scene, motion, None, series, size, format, plan.vector)?
            }
            product => render_vector(scene, motion, product, size, format, plan.vector, page)?,
        };
        (bytes, "none (vector)".to_string(), "none".to_string())
    } else {
        let renderer = renderer.ok_or(JobError::NoRenderer)?;
        let png = match &plan.product {
            Product::Plot { series } => render_plot(
                scene,
                motion,
                Some(&mut *renderer),
                series,
                size,
                format,
                plan.vector,
            )?,
            product => {
                let image = match product {
                    Product::Sheet(grid) => {
                        render_sheet(scene, motion, renderer, *grid, size, deadline)?
                    }
                    Product::Still(t) => {
                        let image = render_image(scene, motion, renderer, *t, size)?;
                        match page.part {
                            Some(part) => crop_image(&image, part),
                            None => image,
                        }
                    }
                    Product::Frames { .. } | Product::Steps(_) | Product::Plot { .. } => {
                        unreachable!("animations are streamed, plots drawn above")
                    }
                };
                let png = time(Stage::Encode, || match page.printed_width {
                    Some(width) => encode_png_printed(&image, width),
                    None => encode_png(&image),
                });
                png.map_err(|source| JobError::Encode {
                    format: "png",
                    source,
                })?
            }
        };
        (png, renderer.adapter_description(), renderer.backend_name())
    };
    // A cropped still is the size of its part.
    let size = page.part.map_or(size, |[_, _, w, h]| [w, h]);
    let manifest = FileManifest {
        adapter,
        backend,
        size,
        fps: times.fps,
        frame_count: frame_times.len() as u64,
        frame_times,
        bytes: bytes.len() as u64,
        sha256: sha256_hex(&bytes),
        ..FileManifest::of_scene(scene, format)
    };
    Ok((bytes, manifest))
}
