// The body: flat-shaded triangles with a key light and ambient light, in linear colour.

// `globals` comes from globals.wgsl, prepended when the shader is loaded.

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.view_proj * vec4<f32>(v.position, 1.0);
    let diffuse = max(dot(normalize(v.normal), globals.light.xyz), 0.0);
    let shade = 0.5 + 0.5 * diffuse;
    out.color = vec4<f32>(v.color.rgb * shade, v.color.a);
    return out;
}

@fragment
fn fs_main(v: VertexOut) -> @location(0) vec4<f32> {
    // Premultiplied alpha.
    return vec4<f32>(v.color.rgb * v.color.a, v.color.a);
}
