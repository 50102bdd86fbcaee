//! The HTML report a reviewer reads: failures first, each with a large view of expected and
//! actual (slider, blink, side by side, the FLIP heatmap with its colour bar and a boost for
//! faint differences, zoom to pixels), passing pairs one line each. Plain HTML, CSS and a little
//! JavaScript, no network, no build step; images are files beside `index.html`, lazy-loaded,
//! or embedded with `self_contained`. The markup is well-formed XML too (tests parse it), so
//! the script avoids `&` and `<`.

use std::io::{self, Write};
use std::path::Path;

use base64::Engine as _;

use super::Tolerance;
use super::report::PairResult;

/// Writes `dir/index.html` for `results` (sorted for review), streaming.
pub(crate) fn write_report(
    dir: &Path,
    expected: &Path,
    actual: &Path,
    results: &[PairResult],
    tolerance: &Tolerance,
    self_contained: bool,
) -> io::Result<()> {
    let path = dir.join("index.html");
    let mut file = rotviz_output::AtomicFile::create(&path)?;
    write_page(
        &mut file,
        dir,
        expected,
        actual,
        results,
        tolerance,
        self_contained,
    )?;
    file.commit()?;
    if self_contained {
        // Everything is in the page now.
        let img = dir.join("img");
        if img.is_dir() {
            std::fs::remove_dir_all(img)?;
        }
    }
    Ok(())
}

/// Escapes text for HTML (and XML) content and attributes.
pub(crate) fn escape(s: &str) -> String {
    rotviz_core::text::escape_xml(s)
}

/// An `id` for a pair: its name with anything outside `[A-Za-z0-9._-]` as `_`.
pub(crate) fn anchor(name: &str) -> String {
    format!("pair-{}", rotviz_core::text::safe_chars(name))
}

const STYLE: &str = "\
body{font:14px/1.4 system-ui,sans-serif;margin:1.5em;color:#222}\
h1{font-size:1.4em;margin:0 0 .3em}h2{font-size:1.05em;margin:0 0 .3em}\
code{font:13px ui-monospace,monospace}\
.fail{color:#b00020}.pass{color:#1b7f2a}\
.pair{border:1px solid #ddd;border-radius:6px;padding:12px;margin:14px 0}\
.metrics{margin:.2em 0 .6em;color:#444}\
.controls{display:flex;gap:1.2em;align-items:center;flex-wrap:wrap;margin-bottom:8px}\
.stage{overflow:auto;max-width:100%;max-height:85vh;background:#f4f4f4;border:1px solid #ccc}\
.frame{position:relative;display:inline-block;line-height:0}\
.frame img{image-rendering:pixelated;display:block;height:auto}\
.frame img.actual,.frame img.heat{position:absolute;left:0;top:0}\
.frame img.heat{display:none}\
.pair.heat .frame img.heat{display:block}.pair.heat .frame img.actual{display:none}\
.pair.boost img.heat{filter:brightness(4) saturate(1.2)}\
.pair.side .frame{display:flex;gap:6px}.pair.side .frame img{position:static!important;display:block!important;clip-path:none!important;visibility:visible!important}\
.pair.side img.expected{order:1}.pair.side img.heat{order:2}.pair.side img.actual{order:3}\
.legend{display:flex;align-items:center;gap:6px;margin-top:6px;font-size:12px;color:#555}\
.legend .bar{width:220px;height:12px;border:1px solid #999;\
background:linear-gradient(to right,#000004,#51127c,#b73779,#fc8961,#fcfdbf)}\
.missing{color:#b00020;font-style:italic}\
ul.passing{columns:3 18em;padding-left:1.2em}ul.passing li{break-inside:avoid}\
.thumb{width:160px;height:auto;vertical-align:middle;margin-right:6px;border:1px solid #ddd}";

const SCRIPT: &str = "\
document.querySelectorAll('.pair').forEach(function(p){\
var f=p.querySelector('.frame'),a=p.querySelector('img.actual'),s=p.querySelector('input.slider'),\
m=p.querySelector('select.mode'),z=p.querySelector('select.zoom'),b=p.querySelector('input.boost');\
if(!f)return;var w=+f.dataset.w,st=p.querySelector('.stage'),timer=null;\
function zoom(){var im=f.querySelectorAll('img'),k=+z.value;\
if(z.value==='fit'){var n=p.classList.contains('side')?im.length:1;\
k=Math.max(0.05,Math.min(8,(st.clientWidth-2-(n-1)*6)/(n*w)))}\
im.forEach(function(i){i.style.width=Math.floor(w*k)+'px'})}\
function slide(){if(a)a.style.clipPath='inset(0 0 0 '+s.value+'%)'}\
function mode(){p.classList.remove('heat','side');if(timer){clearInterval(timer);timer=null;}\
if(a){a.style.visibility='';}s.disabled=m.value!=='slider';\
if(m.value==='slider'){slide()}else if(a){a.style.clipPath='none'}\
if(m.value==='heat'||m.value==='side'){p.classList.add(m.value)}\
if(m.value==='blink'){if(a){timer=setInterval(function(){a.style.visibility=a.style.visibility==='hidden'?'':'hidden'},600)}}zoom()}\
window.addEventListener('resize',zoom);z.addEventListener('change',zoom);s.addEventListener('input',slide);m.addEventListener('change',mode);\
b.addEventListener('change',function(){p.classList.toggle('boost',b.checked)});\
p.classList.toggle('boost',b.checked);zoom();mode();});";

#[allow(clippy::too_many_arguments)]
fn write_page(
    out: &mut dyn Write,
    dir: &Path,
    expected: &Path,
    actual: &Path,
    results: &[PairResult],
    tolerance: &Tolerance,
    self_contained: bool,
) -> io::Result<()> {
    let failed = results.iter().filter(|r| !r.passed()).count();
    let total = results.len();
    let verdict = if failed > 0 { "fail" } else { "pass" };
    let pixels = tolerance.flip_pixels.map_or_else(
        || "max(8, 0.02 % of the pixels)".to_string(),
        |n| n.to_string(),
    );
    write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"/>\
<meta name=\"viewport\" content=\"width=device-width\"/>\
<title>rotviz diff: {failed} of {total} differ</title><style>{STYLE}</style></head><body>\n\
<h1>rotviz diff</h1>\n<p class=\"summary\">expected <code>{}</code>, actual <code>{}</code>: \
<b class=\"{verdict}\">{failed} of {total} pairs differ</b>. Tolerance: FLIP mean ≤ {}, \
pixels over FLIP {} ≤ {pixels}{}.</p>\n",
        escape(&expected.display().to_string()),
        escape(&actual.display().to_string()),
        tolerance.flip_mean,
        tolerance.flip_level,
        if tolerance.exact { ", exact" } else { "" },
    )?;
    let images = Images {
        dir,
        self_contained,
    };
    if failed > 0 {
        writeln!(out, "<section id=\"failures\">")?;
    }
    for r in results.iter().filter(|r| !r.passed()) {
        write_failure(out, &images, r)?;
    }
    if failed > 0 {
        writeln!(out, "</section>")?;
    }
    write_passing(out, &images, results)?;
    writeln!(out, "<script>{SCRIPT}</script></body></html>")
}

/// Where the page's images come from: files beside it, or (self-contained) data URLs.
struct Images<'a> {
    dir: &'a Path,
    self_contained: bool,
}

impl Images<'_> {
    /// The `src` of the image at `rel` (relative to the page's folder), if there is one.
    fn src(&self, rel: &Option<String>) -> io::Result<Option<String>> {
        let Some(rel) = rel else {
            return Ok(None);
        };
        if self.self_contained {
            let bytes = std::fs::read(self.dir.join(rel))?;
            Ok(Some(format!(
                "data:image/png;base64,{}",
                base64::engine::general_purpose::STANDARD.encode(bytes)
            )))
        } else {
            Ok(Some(escape(rel)))
        }
    }
}

/// A pair that differs: its reason and metrics, and the three views (expected, FLIP error,
/// actual) with their controls; or the one side that exists.
fn write_failure(out: &mut dyn Write, images: &Images, r: &PairResult) -> io::Result<()> {
    let reason = r.reason().unwrap_or_default();
    writeln!(
        out,
        "<article class=\"pair\" id=\"{}\"><h2><code>{}</code> <span class=\"fail\">differs</span>: {}</h2>",
        anchor(&r.name),
        escape(&r.name),
        escape(&reason)
    )?;
    let Some(m) = &r.metrics else {
        // Missing on one side: show the side that is there.
        let (side, image) = if r.missing == Some("actual") {
            ("expected", &r.images.expected)
        } else {
            ("actual", &r.images.actual)
        };
        match images.src(image)? {
            Some(s) => write!(
                out,
                "<p>only the {side} frame exists:</p><img loading=\"lazy\" alt=\"{side}\" src=\"{s}\"/>"
            )?,
            None => write!(out, "<p class=\"missing\">missing</p>")?,
        }
        writeln!(out, "</article>")?;
        return Ok(());
    };
    writeln!(
        out,
        "<p class=\"metrics\">{} px over FLIP {} (at most {} allowed), FLIP mean {:.4} (limit {}), \
max {:.3}; largest channel difference {}; {} px ({:.3} %) over channel threshold {}{}</p>",
        m.flip_pixels_over_level,
        r.tolerance.flip_level,
        m.flip_pixels_allowed,
        m.flip_mean,
        r.tolerance.flip_mean,
        m.flip_max,
        m.max_channel_difference,
        m.pixels_over_threshold,
        100.0 * m.share_over_threshold,
        r.tolerance.channel_threshold,
        if m.masked_pixels > 0 {
            format!("; {} px masked", m.masked_pixels)
        } else {
            String::new()
        },
    )?;
    let (Some(e), Some(a)) = (
        images.src(&r.images.expected)?,
        images.src(&r.images.actual)?,
    ) else {
        writeln!(out, "</article>")?;
        return Ok(());
    };
    let heat = images.src(&r.images.heat)?;
    // "fit" first and chosen: the three panels side by side fill the window's width, on a
    // laptop's 1280 px as on a wide screen; 1×–8× show the pixels.
    let options: String =
        std::iter::once("<option value=\"fit\" selected=\"selected\">fit</option>".to_string())
            .chain(
                [1, 2, 4, 8]
                    .iter()
                    .map(|z| format!("<option value=\"{z}\">{z}×</option>")),
            )
            .collect();
    write!(
        out,
        "<div class=\"controls\"><label>view <select class=\"mode\">\
<option value=\"side\" selected=\"selected\">expected | FLIP error | actual</option>\
<option value=\"slider\">slider: expected | actual</option><option value=\"blink\">blink</option>\
<option value=\"heat\">FLIP error alone</option></select></label>\
<label>zoom <select class=\"zoom\">{options}</select></label>\
<label><input type=\"checkbox\" class=\"boost\" checked=\"checked\"/> boost faint differences</label>\
<input type=\"range\" class=\"slider\" min=\"0\" max=\"100\" value=\"50\" aria-label=\"slider\"/></div>\
<div class=\"stage\"><div class=\"frame\" data-w=\"{w}\" data-h=\"{h}\">\
<img class=\"expected\" loading=\"lazy\" alt=\"expected\" width=\"{w}\" height=\"{h}\" src=\"{e}\"/>\
<img class=\"actual\" loading=\"lazy\" alt=\"actual\" width=\"{w}\" height=\"{h}\" src=\"{a}\"/>",
        w = m.width,
        h = m.height,
    )?;
    if let Some(heat) = heat {
        write!(
            out,
            "<img class=\"heat\" loading=\"lazy\" alt=\"FLIP error\" width=\"{w}\" height=\"{h}\" src=\"{heat}\"/>",
            w = m.width,
            h = m.height,
        )?;
    }
    writeln!(
        out,
        "</div></div><div class=\"legend\">FLIP error 0 <span class=\"bar\"></span> 1 \
(black: the same; boosted, faint differences show; the slider shows expected left of it, actual right)</div></article>"
    )?;
    Ok(())
}

/// The pairs within tolerance, each a thumbnail and its numbers.
fn write_passing(out: &mut dyn Write, images: &Images, results: &[PairResult]) -> io::Result<()> {
    let passing: Vec<&PairResult> = results.iter().filter(|r| r.passed()).collect();
    if !passing.is_empty() {
        writeln!(
            out,
            "<section id=\"passing\"><h2 class=\"pass\">{} pairs within tolerance</h2><ul class=\"passing\">",
            passing.len()
        )?;
        for r in passing {
            let m = r.metrics.as_ref().expect("a passing pair has metrics");
            let thumb = match images.src(&r.images.actual)? {
                Some(s) => {
                    format!("<img class=\"thumb\" loading=\"lazy\" alt=\"actual\" src=\"{s}\"/>")
                }
                None => String::new(),
            };
            writeln!(
                out,
                "<li id=\"{}\">{thumb}<code>{}</code> FLIP mean {:.4}, {} px over level</li>",
                anchor(&r.name),
                escape(&r.name),
                m.flip_mean,
                m.flip_pixels_over_level
            )?;
        }
        writeln!(out, "</ul></section>")?;
    }
    Ok(())
}
