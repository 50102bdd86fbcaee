// Per-frame values shared by every shader (the Rust side is `Globals` in src/render/gpu.rs).

struct Globals {
    view_proj: mat4x4<f32>,
    // xyz: direction towards the key light; w unused.
    light: vec4<f32>,
    // xy: viewport in pixels; z: pixels per 720p pixel; w: depth bias for lines (NDC z).
    viewport: vec4<f32>,
    // xy: the image pixel at the target's top-left corner (the target may hold only part of
    // the image; the viewport is moved by as much).
    origin: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

