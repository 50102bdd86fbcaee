//! The pipelines a renderer draws with, built once per device.

use super::{DEPTH_FORMAT, Globals, MeshVertex, SegmentInstance};

/// A renderer's own uniform buffer and its binding.
pub(super) fn globals_binding(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
) -> (wgpu::Buffer, wgpu::BindGroup) {
    let globals = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("globals"),
        size: std::mem::size_of::<Globals>() as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("globals"),
        layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: globals.as_entire_binding(),
        }],
    });
    (globals, bind_group)
}

/// The pipeline of the surfaces: lit, back faces culled, depth-tested and depth-writing.
pub(super) fn mesh_pipeline(
    device: &wgpu::Device,
    pipeline_layout: &wgpu::PipelineLayout,
    mesh_shader: &wgpu::ShaderModule,
    multisample: wgpu::MultisampleState,
    premultiplied: &Option<wgpu::ColorTargetState>,
) -> wgpu::RenderPipeline {
    let mesh_attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("mesh"),
        layout: Some(pipeline_layout),
        vertex: wgpu::VertexState {
            module: mesh_shader,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<MeshVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &mesh_attributes,
            })],
        },
        primitive: wgpu::PrimitiveState {
            cull_mode: Some(wgpu::Face::Back),
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample,
        fragment: Some(wgpu::FragmentState {
            module: mesh_shader,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: std::slice::from_ref(premultiplied),
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// A pipeline of the line segments (one instance each, expanded to a quad by the shader),
/// depth-tested by `compare`.
pub(super) fn line_pipeline(
    device: &wgpu::Device,
    pipeline_layout: &wgpu::PipelineLayout,
    line_shader: &wgpu::ShaderModule,
    multisample: wgpu::MultisampleState,
    premultiplied: &Option<wgpu::ColorTargetState>,
    compare: wgpu::CompareFunction,
    label: &str,
) -> wgpu::RenderPipeline {
    let line_attributes = wgpu::vertex_attr_array![
        0 => Float32x3, 1 => Float32x3, 2 => Float32x4, 3 => Float32x4, 4 => Float32x4
    ];
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(pipeline_layout),
        vertex: wgpu::VertexState {
            module: line_shader,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<SegmentInstance>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &line_attributes,
            })],
        },
        primitive: wgpu::PrimitiveState::default(),
        // Depth-tested, never depth-writing: lines do not hide one another.
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(false),
            depth_compare: Some(compare),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample,
        fragment: Some(wgpu::FragmentState {
            module: line_shader,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: std::slice::from_ref(premultiplied),
        }),
        multiview_mask: None,
        cache: None,
    })
}
