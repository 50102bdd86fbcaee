//! A frame's data for the device: the surfaces' vertices, the lines' segments in their passes,
//! the clear colour and the copy back.

use super::{MeshVertex, PixelBounds, PixelRect, SegmentInstance, tessellate_lines};
use rotviz_core::figure::Frame;

/// The meshes' triangles as vertices (a curved surface's own normals at the corners, else the
/// face's), their pixels added to `bounds`.
pub(super) fn mesh_vertices(
    frame: &Frame,
    view_proj: glam::Mat4,
    width: u32,
    height: u32,
    bounds: &mut PixelBounds,
) -> Vec<MeshVertex> {
    let mut vertices = Vec::new();
    for mesh in &frame.meshes {
        let color = mesh.color.linear();
        for (i, (triangle, normal)) in mesh.triangles.iter().zip(&mesh.normals).enumerate() {
            // A curved surface's own normals at the corners, else the face's.
            let corners = mesh.vertex_normals.get(i).copied().unwrap_or([*normal; 3]);
            for (p, n) in triangle.iter().zip(corners) {
                bounds.add_world(view_proj, width, height, *p, 1.0);
                vertices.push(MeshVertex {
                    position: (*p).into(),
                    normal: n.into(),
                    color,
                });
            }
        }
    }
    vertices
}

/// The frame's line segments in one buffer: the three passes by depth test, then the overlay's.
pub(super) struct Segments {
    pub(super) instances: Vec<SegmentInstance>,
    /// The visible, hidden and always passes' ranges in `instances`.
    pub(super) passes: Vec<std::ops::Range<u32>>,
    /// The overlay's range.
    pub(super) overlay: std::ops::Range<u32>,
}

/// The casings' and lines' segments (casings first: every line is drawn over them) and the
/// overlay's, their pixels added to `bounds`.
pub(super) fn segment_instances(
    frame: &Frame,
    view_proj: glam::Mat4,
    overlay_proj: glam::Mat4,
    width: u32,
    height: u32,
    bounds: &mut PixelBounds,
) -> Segments {
    // Casings first: every line is drawn over them.
    let lines = frame.casings.iter().chain(&frame.lines);
    let passes = tessellate_lines(lines, view_proj, width, height);
    let mut instances: Vec<SegmentInstance> = Vec::new();
    let mut ranges = Vec::new();
    for list in [&passes.visible, &passes.hidden, &passes.always] {
        bounds.add_segments(list, view_proj, width, height);
        let start = instances.len() as u32;
        instances.extend_from_slice(list);
        ranges.push(start..instances.len() as u32);
    }
    let overlay = {
        let passes = tessellate_lines(&frame.overlay, overlay_proj, width, height);
        bounds.add_segments(&passes.always, overlay_proj, width, height);
        let start = instances.len() as u32;
        instances.extend_from_slice(&passes.always);
        start..instances.len() as u32
    };
    Segments {
        instances,
        passes: ranges,
        overlay,
    }
}

/// The background as the premultiplied clear colour of a target.
pub(super) fn premultiplied_clear(background: rotviz_core::figure::Color) -> wgpu::Color {
    let [r, g, b, a] = background.linear();
    wgpu::Color {
        r: (r * a) as f64,
        g: (g * a) as f64,
        b: (b * a) as f64,
        a: a as f64,
    }
}

/// Copies the drawn target's `crop`-sized pixels into `readback`, rows `padded_row` apart.
pub(super) fn copy_to_readback(
    encoder: &mut wgpu::CommandEncoder,
    resolve: &wgpu::Texture,
    readback: &wgpu::Buffer,
    crop: PixelRect,
    padded_row: u32,
) {
    encoder.copy_texture_to_buffer(
        resolve.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: readback,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded_row),
                rows_per_image: Some(crop.height),
            },
        },
        wgpu::Extent3d {
            width: crop.width,
            height: crop.height,
            depth_or_array_layers: 1,
        },
    );
}

/// A frame's vertex buffers: the surfaces' triangles and the lines' segments.
pub(super) struct FrameBuffers {
    pub(super) vertex: Option<wgpu::Buffer>,
    pub(super) vertex_count: u32,
    pub(super) instance: Option<wgpu::Buffer>,
    pub(super) segments: Segments,
}
