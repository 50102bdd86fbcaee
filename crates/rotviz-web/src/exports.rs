//! The viewer's interface to the page's script: plain WebAssembly exports (numbers in, numbers
//! out; text through the module's memory), so the page needs no generated glue. One viewer per
//! page; the last text made (an SVG, a caption, an error) waits in `OUT` until the next.

use std::cell::RefCell;

use super::Viewer;

thread_local! {
    static VIEWER: RefCell<Option<Viewer>> = const { RefCell::new(None) };
    static OUT: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
}

fn put(text: String) -> usize {
    OUT.with(|out| {
        *out.borrow_mut() = text.into_bytes();
        out.borrow().len()
    })
}

fn with_viewer<T>(f: impl FnOnce(&mut Viewer) -> T, otherwise: T) -> T {
    VIEWER.with(|v| v.borrow_mut().as_mut().map(f).unwrap_or(otherwise))
}

/// Room for `len` bytes the script writes (a scene's TOML); given back by [`rotviz_free`].
#[unsafe(no_mangle)]
pub extern "C" fn rotviz_alloc(len: usize) -> *mut u8 {
    let mut buffer = Vec::<u8>::with_capacity(len);
    let ptr = buffer.as_mut_ptr();
    std::mem::forget(buffer);
    ptr
}

/// # Safety
/// `ptr` and `len` as [`rotviz_alloc`] gave them.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rotviz_free(ptr: *mut u8, len: usize) {
    // SAFETY: the caller gives back what rotviz_alloc made, with its capacity.
    drop(unsafe { Vec::from_raw_parts(ptr, 0, len) });
}

/// Where the last text made starts.
#[unsafe(no_mangle)]
pub extern "C" fn rotviz_out_ptr() -> *const u8 {
    OUT.with(|out| out.borrow().as_ptr())
}

/// Reads the scene (TOML, `len` bytes at `ptr`): 0 when it loads, else the length of its error
/// (at its line and column, as the CLI says it) waiting at [`rotviz_out_ptr`].
///
/// # Safety
/// `ptr` holds `len` bytes (written after [`rotviz_alloc`]).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rotviz_load(ptr: *const u8, len: usize) -> usize {
    // SAFETY: the script wrote `len` bytes there.
    let bytes = unsafe { std::slice::from_raw_parts(ptr, len) };
    let made = std::str::from_utf8(bytes)
        .map_err(|_| "the scene is not UTF-8".to_string())
        .and_then(Viewer::new);
    match made {
        Ok(viewer) => {
            VIEWER.with(|v| *v.borrow_mut() = Some(viewer));
            0
        }
        Err(e) => put(e).max(1),
    }
}

#[unsafe(no_mangle)]
pub extern "C" fn rotviz_duration() -> f64 {
    with_viewer(|v| v.duration(), 0.0)
}

#[unsafe(no_mangle)]
pub extern "C" fn rotviz_fps() -> f64 {
    with_viewer(|v| v.fps(), 30.0)
}

#[unsafe(no_mangle)]
pub extern "C" fn rotviz_home_azimuth() -> f64 {
    with_viewer(|v| v.home_view().0, 0.0)
}

#[unsafe(no_mangle)]
pub extern "C" fn rotviz_home_elevation() -> f64 {
    with_viewer(|v| v.home_view().1, 0.0)
}

#[unsafe(no_mangle)]
pub extern "C" fn rotviz_scene_width() -> u32 {
    with_viewer(|v| v.scene_size()[0], 1280)
}

#[unsafe(no_mangle)]
pub extern "C" fn rotviz_scene_height() -> u32 {
    with_viewer(|v| v.scene_size()[1], 720)
}

/// The figure at `t` from `azimuth`, `elevation` at `zoom`, `width`×`height` pixels: the length
/// of its SVG at [`rotviz_out_ptr`].
#[unsafe(no_mangle)]
pub extern "C" fn rotviz_draw(
    t: f64,
    azimuth: f64,
    elevation: f64,
    zoom: f64,
    width: u32,
    height: u32,
) -> usize {
    let svg = with_viewer(
        |v| v.svg(t, azimuth, elevation, zoom, [width, height]),
        String::new(),
    );
    put(svg)
}

/// The instant's caption (t, and φ θ ψ where the motion is given by them): its length.
#[unsafe(no_mangle)]
pub extern "C" fn rotviz_caption(t: f64) -> usize {
    put(with_viewer(|v| v.caption(t), String::new()))
}

/// How many typefaces the SVG may name (the page loads each from here).
#[unsafe(no_mangle)]
pub extern "C" fn rotviz_fonts() -> usize {
    rotviz_core::figure::Typeface::ALL.len()
}

/// Gives the viewer typeface `i`'s font file, `len` bytes at `ptr` (from [`rotviz_alloc`]),
/// before the first scene is read: the module carries no fonts, the page the ones its scene
/// shows.
///
/// # Safety
///
/// `ptr` and `len` as [`rotviz_alloc`] gave them, the bytes written.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rotviz_provide_font(i: usize, ptr: *const u8, len: usize) {
    let face = rotviz_core::figure::Typeface::ALL[i % rotviz_fonts()];
    // SAFETY: the page wrote `len` bytes at `ptr`, which `rotviz_alloc` gave it.
    let bytes = unsafe { std::slice::from_raw_parts(ptr, len) };
    #[cfg(target_arch = "wasm32")]
    face.provide(bytes.to_vec());
    #[cfg(not(target_arch = "wasm32"))]
    let _ = (face, bytes);
}

/// The family name of typeface `i`: its length at [`rotviz_out_ptr`].
#[unsafe(no_mangle)]
pub extern "C" fn rotviz_font_family(i: usize) -> usize {
    put(rotviz_core::figure::Typeface::ALL[i % rotviz_fonts()]
        .family()
        .to_string())
}
