//! The vector backend: a [`Frame`](rotviz_core::figure::Frame) resolved into a flat 2D
//! [`Drawing`], with the parts of lines behind the body clipped exactly (not by a depth
//! buffer), printed as SVG paths and text, and PDF made from that SVG by svg2pdf. It reads the
//! same Frame as the raster renderer and needs no GPU; the CPU rasteriser fills its Drawing.

#![deny(missing_docs)]

mod drawing;
mod hidden;
mod layers;
mod svg;

pub use drawing::{Anchor, Drawing, Halo, Item, Layer, PathSegment};
pub use layers::{Layers, split_layers};
pub use svg::{drawing_svg, frame_svg, frame_svg_part, sheet_svg};

#[cfg(feature = "pdf")]
use std::sync::OnceLock;

/// Why a vector file could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VectorError {
    #[error(
        "this rotviz was built without PDF support (the `pdf` cargo feature); rebuild with default features, or write .svg"
    )]
    /// PDF was asked of a build without the `pdf` feature.
    PdfUnavailable,
    #[error("converting the figure to PDF failed: {0}")]
    /// The PDF converter failed.
    Pdf(String),
    #[error("reading back the SVG failed: {0}")]
    /// The SVG could not be read back (for PDF, or text as paths).
    Svg(String),
}

/// Vertical metrics of a label font, as the raster renderer's text layout uses them.
pub(crate) struct FontMetrics {
    /// How far the baseline lies below the middle of a line of text, in font sizes: the layout
    /// centres ascent + descent in the line.
    pub baseline_from_centre: f32,
}

pub(crate) fn font_metrics(face: rotviz_core::figure::Typeface) -> FontMetrics {
    // In the browser viewer, a face its page did not give is set in the first one it gave.
    let Some(parsed) = std::iter::once(face)
        .chain(rotviz_core::figure::Typeface::ALL)
        .find_map(|f| ttf_parser::Face::parse(f.data(), 0).ok())
    else {
        return FontMetrics {
            baseline_from_centre: 0.35,
        };
    };
    let em = parsed.units_per_em() as f32;
    let (ascent, descent) = (
        parsed.ascender() as f32 / em,
        -(parsed.descender() as f32) / em,
    );
    FontMetrics {
        baseline_from_centre: 0.5 * (ascent - descent),
    }
}

/// The fonts a figure's text uses (DejaVu Sans, embedded in the binary), for reading the SVG
/// back: PDF conversion, text to outlines, and tests that rasterise it.
#[cfg(feature = "pdf")]
pub(crate) fn font_database() -> std::sync::Arc<usvg::fontdb::Database> {
    static DB: OnceLock<std::sync::Arc<usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        for face in rotviz_core::figure::Typeface::ALL {
            db.load_font_data(face.data().to_vec());
        }
        std::sync::Arc::new(db)
    })
    .clone()
}

/// Parses an SVG that rotviz wrote, with its fonts.
#[cfg(feature = "pdf")]
pub fn parse_svg(svg: &str) -> Result<usvg::Tree, VectorError> {
    let options = usvg::Options {
        fontdb: font_database(),
        font_family: rotviz_core::figure::Typeface::Sans.family().into(),
        ..Default::default()
    };
    usvg::Tree::from_str(svg, &options).map_err(|e| VectorError::Svg(e.to_string()))
}

/// Pixels per inch of the PDF page: a 1280×720 figure becomes a 960×540 pt (13.33×7.5 in) page,
/// the size of a 16:9 slide.
pub const PDF_DPI: f32 = 96.0;

/// The SVG as a one-page PDF, the page the figure's size at [`PDF_DPI`], vector all through.
/// Text stays text, with DejaVu Sans embedded as a subset, unless `text_as_paths`.
pub fn svg_to_pdf(svg: &str, text_as_paths: bool) -> Result<Vec<u8>, VectorError> {
    #[cfg(feature = "pdf")]
    {
        let tree = parse_svg(svg)?;
        let conversion = svg2pdf::ConversionOptions {
            embed_text: !text_as_paths,
            ..Default::default()
        };
        let page = svg2pdf::PageOptions { dpi: PDF_DPI };
        let mut pdf = svg2pdf::to_pdf(&tree, conversion, page)
            .map_err(|e| VectorError::Pdf(e.to_string()))?;
        sort_resource_entries(&mut pdf);
        Ok(pdf)
    }
    #[cfg(not(feature = "pdf"))]
    {
        let _ = (svg, text_as_paths);
        Err(VectorError::PdfUnavailable)
    }
}

/// One page of a multipage PDF: an SVG document, its text kept or as outlines.
#[derive(Debug, Clone, PartialEq)]
pub struct PdfPage {
    /// The page's drawing, as [`drawing_svg`] writes it.
    pub svg: String,
    /// Glyph outlines instead of text (and so no font embedded for this page).
    pub text_as_paths: bool,
}

/// SVG documents as the pages of one PDF, each page the size of its SVG at [`PDF_DPI`], in
/// order. Each page is one form XObject made by svg2pdf with its own resources, so a font is
/// embedded once per page that keeps its text.
pub fn pages_to_pdf(pages: &[PdfPage]) -> Result<Vec<u8>, VectorError> {
    #[cfg(feature = "pdf")]
    {
        use pdf_writer::{Content, Finish, Name, Pdf, Rect, Ref, TextStr};
        let mut alloc = Ref::new(1);
        let catalog = alloc.bump();
        let tree_ref = alloc.bump();
        let mut pdf = Pdf::new();
        // Nothing past PDF 1.5 is used (transparency is 1.4); pdfTeX warns above 1.5.
        pdf.set_version(1, 5);
        let mut kids = Vec::with_capacity(pages.len());
        for page in pages {
            let tree = parse_svg(&page.svg)?;
            let conversion = svg2pdf::ConversionOptions {
                embed_text: !page.text_as_paths,
                ..Default::default()
            };
            let (chunk, drawing) = svg2pdf::to_chunk(&tree, conversion)
                .map_err(|e| VectorError::Pdf(e.to_string()))?;
            let mut renumbered = std::collections::HashMap::new();
            let chunk =
                chunk.renumber(|old| *renumbered.entry(old).or_insert_with(|| alloc.bump()));
            let drawing = renumbered[&drawing];
            let (page_ref, content_ref) = (alloc.bump(), alloc.bump());
            let scale = 72.0 / PDF_DPI;
            let (w, h) = (tree.size().width() * scale, tree.size().height() * scale);
            // The XObject is one point square: the content stretches it over the page.
            let mut content = Content::new();
            content.transform([w, 0.0, 0.0, h, 0.0, 0.0]);
            content.x_object(Name(b"D0"));
            pdf.stream(content_ref, &content.finish());
            let mut writer = pdf.page(page_ref);
            writer
                .media_box(Rect::new(0.0, 0.0, w, h))
                .parent(tree_ref)
                .contents(content_ref);
            writer.resources().x_objects().pair(Name(b"D0"), drawing);
            writer.finish();
            pdf.extend(&chunk);
            kids.push(page_ref);
        }
        pdf.pages(tree_ref).count(kids.len() as i32).kids(kids);
        pdf.catalog(catalog).pages(tree_ref);
        pdf.document_info(alloc.bump()).producer(TextStr("rotviz"));
        let mut bytes = pdf.finish();
        sort_resource_entries(&mut bytes);
        Ok(bytes)
    }
    #[cfg(not(feature = "pdf"))]
    {
        let _ = pages;
        Err(VectorError::PdfUnavailable)
    }
}

/// svg2pdf 0.13 lists a page's resources (`/gs3 10 0 R`, one a line) in hash-map order, which
/// differs from run to run. Sorting each run of such lines outside streams gives the same
/// bytes every time; the lines only trade places, so every object's offset, and with them the
/// cross-reference table, stays right.
#[cfg_attr(not(feature = "pdf"), allow(dead_code))]
fn sort_resource_entries(pdf: &mut [u8]) {
    fn is_entry(line: &[u8]) -> bool {
        let text = match std::str::from_utf8(line) {
            Ok(t) => t.trim(),
            Err(_) => return false,
        };
        let mut words = text.split(' ');
        let (Some(name), Some(number), Some(generation), Some("R"), None) = (
            words.next(),
            words.next(),
            words.next(),
            words.next(),
            words.next(),
        ) else {
            return false;
        };
        name.len() > 1
            && name.starts_with('/')
            && name[1..].bytes().all(|b| b.is_ascii_alphanumeric())
            && number.bytes().all(|b| b.is_ascii_digit())
            && generation == "0"
    }
    // Resource names are a prefix and a number: order by prefix, then by the number's value.
    fn key(line: &[u8]) -> (Vec<u8>, u64) {
        let name = line
            .iter()
            .skip_while(|b| b.is_ascii_whitespace())
            .take_while(|b| !b.is_ascii_whitespace())
            .copied()
            .collect::<Vec<u8>>();
        let split = name
            .iter()
            .rposition(|b| !b.is_ascii_digit())
            .map_or(0, |i| i + 1);
        let number = std::str::from_utf8(&name[split..])
            .ok()
            .and_then(|n| n.parse().ok())
            .unwrap_or(0);
        (name[..split].to_vec(), number)
    }
    // Lines as (start, end) byte ranges, end exclusive of the newline; streams skipped.
    let mut lines = Vec::new();
    let mut start = 0;
    let mut in_stream = false;
    for (i, &b) in pdf.iter().enumerate() {
        if b != b'\n' {
            continue;
        }
        let line = &pdf[start..i];
        if in_stream {
            in_stream = line != b"endstream";
        } else if line == b"stream" {
            in_stream = true;
        } else {
            lines.push((start, i));
        }
        start = i + 1;
    }
    let mut i = 0;
    while i < lines.len() {
        let mut j = i;
        while j < lines.len()
            && is_entry(&pdf[lines[j].0..lines[j].1])
            && (j == i || lines[j].0 == lines[j - 1].1 + 1)
        {
            j += 1;
        }
        if j - i > 1 {
            let (from, to) = (lines[i].0, lines[j - 1].1);
            let mut block: Vec<Vec<u8>> = lines[i..j]
                .iter()
                .map(|&(a, b)| pdf[a..b].to_vec())
                .collect();
            block.sort_by_key(|line| key(line));
            let joined = block.join(&b'\n');
            pdf[from..to].copy_from_slice(&joined);
        }
        i = j.max(i + 1);
    }
}

/// The SVG with its text turned into outlines (for tools that lack the font), as usvg writes
/// it back.
pub fn svg_text_to_paths(svg: &str) -> Result<String, VectorError> {
    #[cfg(feature = "pdf")]
    {
        let tree = parse_svg(svg)?;
        Ok(tree.to_string(&usvg::WriteOptions::default()))
    }
    #[cfg(not(feature = "pdf"))]
    {
        let _ = svg;
        Err(VectorError::PdfUnavailable)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_entries_are_sorted_in_place() {
        let pdf = b"<<\n  /ExtGState <<\n    /gs10 12 0 R\n    /gs2 9 0 R\n    /gs1 8 0 R\n  >>\n  /Font <<\n    /f0 5 0 R\n  >>\n>>\nstream\n /b 2 0 R\n /a 1 0 R\nendstream\n";
        let mut sorted = pdf.to_vec();
        sort_resource_entries(&mut sorted);
        let text = String::from_utf8(sorted).unwrap();
        assert_eq!(
            text,
            "<<\n  /ExtGState <<\n    /gs1 8 0 R\n    /gs2 9 0 R\n    /gs10 12 0 R\n  >>\n  /Font <<\n    /f0 5 0 R\n  >>\n>>\nstream\n /b 2 0 R\n /a 1 0 R\nendstream\n"
        );
    }
}
