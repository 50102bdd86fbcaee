// Thick anti-aliased lines and arrowheads, one instance per segment, expanded to a screen-space
// quad here and shaded by distance in pixels (round caps, dashes measured in pixels).

// `globals` comes from globals.wgsl, prepended when the shader is loaded.

struct Instance {
    @location(0) p0: vec3<f32>,
    @location(1) p1: vec3<f32>,
    @location(2) color: vec4<f32>,
    // x: half width (px), y: dash on (px, 0 = solid), z: dash off (px), w: dash offset (px).
    @location(3) style: vec4<f32>,
    // x: kind (0 segment, 1 arrowhead), y: arrow length (px), z: arrow half-width (px).
    @location(4) shape: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
    @location(1) @interpolate(flat) s0: vec2<f32>,
    @location(2) @interpolate(flat) s1: vec2<f32>,
    @location(3) @interpolate(flat) style: vec4<f32>,
    @location(4) @interpolate(flat) shape: vec4<f32>,
    // The segment's direction in pixels and its length: the same for every fragment.
    @location(5) @interpolate(flat) dir: vec3<f32>,
};

fn to_pixels(clip: vec4<f32>) -> vec2<f32> {
    let ndc = clip.xy / clip.w;
    return vec2<f32>((ndc.x * 0.5 + 0.5) * globals.viewport.x, (0.5 - ndc.y * 0.5) * globals.viewport.y);
}

@vertex
fn vs_main(@builtin(vertex_index) corner: u32, inst: Instance) -> VertexOut {
    let c0 = globals.view_proj * vec4<f32>(inst.p0, 1.0);
    let c1 = globals.view_proj * vec4<f32>(inst.p1, 1.0);
    let s0 = to_pixels(c0);
    let s1 = to_pixels(c1);
    var d = s1 - s0;
    let len = length(d);
    d = select(vec2<f32>(1.0, 0.0), d / max(len, 1e-6), len > 1e-6);
    let n = vec2<f32>(-d.y, d.x);
    // Corners 0..5 of two triangles: (along, across) in {0, 1} × {−1, 1}.
    var along = array<f32, 6>(0.0, 1.0, 1.0, 0.0, 1.0, 0.0);
    var across = array<f32, 6>(-1.0, -1.0, 1.0, -1.0, 1.0, 1.0);
    let a = along[corner];
    let b = across[corner];
    var pixel: vec2<f32>;
    var base: vec4<f32>;
    if (inst.shape.x < 0.5) {
        let r = inst.style.x + 1.0;
        pixel = mix(s0 - d * r, s1 + d * r, a) + n * (b * r);
        base = select(c0, c1, a > 0.5);
    } else {
        let r = 1.0;
        let tip = s1 + d * r;
        let back = s1 - d * (inst.shape.y + r);
        pixel = mix(back, tip, a) + n * (b * (inst.shape.z + r));
        base = c1;
    }
    // Back to clip space at the endpoint's depth, nudged towards the eye so that lines on a
    // face are in front of it.
    let ndc = vec2<f32>(pixel.x / globals.viewport.x * 2.0 - 1.0, 1.0 - pixel.y / globals.viewport.y * 2.0);
    var out: VertexOut;
    out.clip = vec4<f32>(ndc * base.w, base.z - globals.viewport.w * base.w, base.w);
    out.color = inst.color;
    out.s0 = s0;
    out.s1 = s1;
    out.style = inst.style;
    out.shape = inst.shape;
    out.dir = vec3<f32>(d, len);
    return out;
}

@fragment
fn fs_main(v: VertexOut) -> @location(0) vec4<f32> {
    // The fragment's pixel in the whole image.
    let p = v.clip.xy + globals.origin.xy;
    let d = v.dir.xy;
    let len = v.dir.z;
    let n = vec2<f32>(-d.y, d.x);
    let rel = p - v.s0;
    let along = dot(rel, d);
    let across = dot(rel, n);
    var dist: f32;
    if (v.shape.x < 0.5) {
        let half_width = v.style.x;
        var along_gap = max(max(-along, along - len), 0.0);
        if (v.style.y > 0.0) {
            // Distance to the nearest dash (dashes are capsules along the line).
            let period = v.style.y + v.style.z;
            let s = clamp(along, 0.0, len) + v.style.w;
            let local = s - floor(s / period) * period;
            let outside = select(min(local - v.style.y, period - local), 0.0, local <= v.style.y);
            along_gap = max(along_gap, outside);
        }
        dist = length(vec2<f32>(along_gap, across)) - half_width;
    } else {
        // Signed distance to the triangle tip (s1) – base (s1 − d·length, half-width w).
        let l = v.shape.y;
        let w = v.shape.z;
        let x = along - len;
        // Local frame: tip at (0, 0), base at x = −l; distances to the slanted sides and the back.
        let slanted = (abs(across) * l + x * w) / length(vec2<f32>(l, w));
        let back = -l - x;
        dist = max(slanted, back);
    }
    let coverage = clamp(0.5 - dist, 0.0, 1.0);
    let alpha = v.color.a * coverage;
    // No discard where alpha is 0 (premultiplied, it leaves the pixel as it was): a shader
    // that may discard is depth-tested only after it runs, and software rasterisers then shade
    // every fragment of a line hidden behind the body, or shown in front of it in the hidden
    // pass. Without, they test depth first and skip whole blocks.
    return vec4<f32>(v.color.rgb * alpha, alpha);
}
