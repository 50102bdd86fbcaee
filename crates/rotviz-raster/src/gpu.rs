//! The wgpu device, pipelines and targets, reused across frames.

use rotviz_core::figure::REFERENCE_HEIGHT;
use std::sync::{Arc, Mutex};

use wgpu::util::DeviceExt;

use super::backend::{Backend, backends};
use super::drawn::MappedRows;
use super::text::Labels;
use super::{
    Image, PixelBounds, PixelRect, RenderError, SegmentInstance, crop_size, tessellate_lines,
};
use rotviz_core::figure::{Frame, overlay_projection};
use rotviz_core::image::{DrawnImage, DrawnPixels};

mod frame_data;
mod pipelines;

use frame_data::{
    FrameBuffers, Segments, copy_to_readback, mesh_vertices, premultiplied_clear, segment_instances,
};
use pipelines::{globals_binding, line_pipeline, mesh_pipeline};

const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// How far lines are pulled towards the eye (NDC depth), so that edges on a face count as
/// visible.
const LINE_DEPTH_BIAS: f32 = 1.5e-3;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    light: [f32; 4],
    viewport: [f32; 4],
    origin: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct MeshVertex {
    position: [f32; 3],
    normal: [f32; 3],
    color: [f32; 4],
}

/// Render targets of one size: the part of an image a frame draws on (see [`crop_size`]).
struct Targets {
    width: u32,
    height: u32,
    multisampled: Option<wgpu::TextureView>,
    resolve: wgpu::Texture,
    resolve_view: wgpu::TextureView,
    depth: wgpu::TextureView,
}

/// How many target sizes are kept: the drawn part's size changes from frame to frame, within
/// a few steps of [`CROP_STEP`](crate::CROP_STEP).
const TARGETS_KEPT: usize = 6;
/// The readback buffers for images of one size. A frame's pixels stay in its buffer, mapped,
/// until the image is dropped (an encoder thread reads them there, and a software adapter's
/// thread copies nothing more); then the buffer comes back to be unmapped and used again.
struct Readback {
    width: u32,
    height: u32,
    /// Unmapped, free to copy into.
    free: Vec<wgpu::Buffer>,
    /// Where images send their buffers when they are dropped (still mapped).
    home: std::sync::mpsc::Sender<wgpu::Buffer>,
    returned: std::sync::mpsc::Receiver<wgpu::Buffer>,
}

/// The bytes a row of `width` RGBA8 pixels takes in a readback buffer (rows are aligned).
fn padded_row(width: u32) -> u32 {
    (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT
}

/// A second device of a software adapter, to be opened ([`Renderer::another_device`]).
pub struct AnotherDevice {
    choice: Backend,
    samples: u32,
    description: String,
}

impl AnotherDevice {
    /// Opens it; `None` where it fails or finds another adapter (which would draw other
    /// pixels).
    pub fn open(self) -> Option<Renderer> {
        let other = Renderer::new(self.choice, Some(self.samples)).ok()?;
        (other.adapter_description() == self.description).then_some(other)
    }
}

/// A frame submitted to the device whose pixels are not read back yet.
pub struct PendingImage {
    buffer: wgpu::Buffer,
    padded_row: u32,
    width: u32,
    height: u32,
    /// The part of the image that was drawn and copied; the rest is background.
    drawn: PixelRect,
    transparent: bool,
    submission: wgpu::SubmissionIndex,
    mapped: std::sync::mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>,
}

/// An offscreen renderer: one device, its pipelines and targets, reused frame after frame.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    max_side: u32,
    samples: u32,
    globals: wgpu::Buffer,
    globals_layout: wgpu::BindGroupLayout,
    bind_group: wgpu::BindGroup,
    /// The uniforms of the flat overlay (panels): pixels in place of the camera.
    overlay_globals: wgpu::Buffer,
    overlay_bind_group: wgpu::BindGroup,
    mesh_pipeline: wgpu::RenderPipeline,
    /// Visible (≤), hidden (>) and always-drawn lines.
    line_pipelines: [wgpu::RenderPipeline; 3],
    labels: Labels,
    /// The backend it was opened with (for [`another_device`](Self::another_device)).
    choice: Backend,
    /// Most recently used last.
    targets: Vec<Targets>,
    readback: Option<Readback>,
    /// Whether targets hold only the part of the image a frame can touch (always, but in the
    /// test that compares with the whole).
    crop: bool,
    /// The pixels the last frame submitted could touch (before rounding up to a crop).
    touched: PixelRect,
    /// The first device error wgpu reported outside any error scope (by default it would
    /// panic, or log and draw nothing); collected frames check it.
    device_error: Arc<Mutex<Option<String>>>,
}

impl Renderer {
    /// Opens an adapter of the chosen backend and builds the pipelines for `samples` (1 or 4).
    ///
    /// `None` chooses: 4× on a GPU; 1× on a software adapter (llvmpipe, lavapipe), where 4×
    /// costs about 11 ms a 720p frame and adds nothing visible, since lines, arrowheads and
    /// text are anti-aliased analytically and the box's silhouette is drawn over by its edges.
    pub fn new(choice: Backend, samples: Option<u32>) -> Result<Self, RenderError> {
        let mut renderer = Self::open(choice, samples)?;
        renderer.choice = choice;
        Ok(renderer)
    }

    /// How to open a second device of this adapter, with its own queue: lavapipe draws on
    /// its queue's thread, so two devices draw two frames at once on two cores where one
    /// device draws them one after the other. `None` for a GPU, and for llvmpipe through GL,
    /// where every context of the process shares one rasteriser (measured: slower).
    pub fn another_device(&self) -> Option<AnotherDevice> {
        let lavapipe = self.info.device_type == wgpu::DeviceType::Cpu
            && self.info.backend == wgpu::Backend::Vulkan;
        lavapipe.then(|| AnotherDevice {
            choice: self.choice,
            samples: self.samples,
            description: self.adapter_description(),
        })
    }

    fn open(choice: Backend, samples: Option<u32>) -> Result<Self, RenderError> {
        let mut tried = Vec::new();
        let mut found = None;
        for backends in backends(choice) {
            let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
            desc.backends = backends;
            let instance = wgpu::Instance::new(desc);
            let options = wgpu::RequestAdapterOptions::default();
            match pollster::block_on(instance.request_adapter(&options)) {
                Ok(adapter) => {
                    found = Some(adapter);
                    break;
                }
                Err(e) => tried.push(format!("{backends:?}: {e}")),
            }
        }
        let adapter = found.ok_or_else(|| RenderError::NoAdapter {
            tried: tried.join("; "),
        })?;
        let info = adapter.get_info();
        let limits = adapter.limits();
        let samples = samples.unwrap_or(if info.device_type == wgpu::DeviceType::Cpu {
            1
        } else {
            4
        });
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("rotviz"),
            required_limits: limits.clone(),
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device(e.to_string()))?;
        let device_error: Arc<Mutex<Option<String>>> = Arc::default();
        let slot = device_error.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            let mut slot = slot.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
            slot.get_or_insert_with(|| e.to_string());
        }));
        Ok(Self::on_device(
            device,
            queue,
            info,
            limits.max_texture_dimension_2d,
            samples,
            device_error,
        ))
    }

    /// The same device with pipelines for `samples` (1 or 4) samples per pixel: for a caller
    /// that keeps one adapter open and meets scenes that ask for either.
    pub fn with_samples(&self, samples: u32) -> Self {
        let mut renderer = Self::on_device(
            self.device.clone(),
            self.queue.clone(),
            self.info.clone(),
            self.max_side,
            samples,
            self.device_error.clone(),
        );
        renderer.choice = self.choice;
        renderer
    }

    /// Builds the pipelines on an open device.
    fn on_device(
        device: wgpu::Device,
        queue: wgpu::Queue,
        info: wgpu::AdapterInfo,
        max_side: u32,
        samples: u32,
        device_error: Arc<Mutex<Option<String>>>,
    ) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let (globals, bind_group) = globals_binding(&device, &layout);
        let (overlay_globals, overlay_bind_group) = globals_binding(&device, &layout);
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("rotviz"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let mesh_shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("mesh.wgsl"),
            source: wgpu::ShaderSource::Wgsl(
                concat!(
                    include_str!("../shaders/globals.wgsl"),
                    include_str!("../shaders/mesh.wgsl")
                )
                .into(),
            ),
        });
        let line_shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("line.wgsl"),
            source: wgpu::ShaderSource::Wgsl(
                concat!(
                    include_str!("../shaders/globals.wgsl"),
                    include_str!("../shaders/line.wgsl")
                )
                .into(),
            ),
        });
        let premultiplied = Some(wgpu::ColorTargetState {
            format: COLOR_FORMAT,
            blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
            write_mask: wgpu::ColorWrites::ALL,
        });
        let multisample = wgpu::MultisampleState {
            count: samples,
            ..Default::default()
        };
        let mesh_pipeline = mesh_pipeline(
            &device,
            &pipeline_layout,
            &mesh_shader,
            multisample,
            &premultiplied,
        );
        let line_pipeline = |compare: wgpu::CompareFunction, label: &str| {
            let shader = &line_shader;
            line_pipeline(
                &device,
                &pipeline_layout,
                shader,
                multisample,
                &premultiplied,
                compare,
                label,
            )
        };
        let line_pipelines = [
            line_pipeline(wgpu::CompareFunction::LessEqual, "lines visible"),
            line_pipeline(wgpu::CompareFunction::Greater, "lines hidden"),
            line_pipeline(wgpu::CompareFunction::Always, "lines always"),
        ];
        let labels = Labels::new(&device, &queue, COLOR_FORMAT, DEPTH_FORMAT, samples);
        Self {
            device,
            queue,
            max_side,
            info,
            samples,
            globals,
            globals_layout: layout,
            bind_group,
            overlay_globals,
            overlay_bind_group,
            mesh_pipeline,
            line_pipelines,
            labels,
            choice: Backend::Auto,
            targets: Vec::new(),
            readback: None,
            crop: true,
            touched: PixelRect::full(0, 0),
            device_error,
        }
    }

    /// Another renderer on the same device: the adapter is opened and the pipelines built once,
    /// and each sibling keeps its own uniforms, text atlas and targets, so siblings can draw
    /// on separate threads at once (a service's workers).
    pub fn sibling(&self) -> Self {
        let (globals, bind_group) = globals_binding(&self.device, &self.globals_layout);
        let (overlay_globals, overlay_bind_group) =
            globals_binding(&self.device, &self.globals_layout);
        Self {
            device: self.device.clone(),
            queue: self.queue.clone(),
            info: self.info.clone(),
            max_side: self.max_side,
            samples: self.samples,
            globals,
            globals_layout: self.globals_layout.clone(),
            bind_group,
            overlay_globals,
            overlay_bind_group,
            mesh_pipeline: self.mesh_pipeline.clone(),
            line_pipelines: self.line_pipelines.clone(),
            labels: Labels::new(
                &self.device,
                &self.queue,
                COLOR_FORMAT,
                DEPTH_FORMAT,
                self.samples,
            ),
            choice: self.choice,
            targets: Vec::new(),
            readback: None,
            crop: self.crop,
            touched: PixelRect::full(0, 0),
            device_error: self.device_error.clone(),
        }
    }

    /// The device error reported since the renderer was made, if any, as a `RenderError`.
    fn check_device(&self) -> Result<(), RenderError> {
        let slot = self
            .device_error
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        match slot.as_ref() {
            Some(message) => Err(RenderError::Device(message.clone())),
            None => Ok(()),
        }
    }

    /// The adapter, in words: name, backend and driver.
    pub fn adapter_description(&self) -> String {
        let i = &self.info;
        let driver = if i.driver_info.is_empty() {
            i.driver.clone()
        } else {
            format!("{} {}", i.driver, i.driver_info)
        };
        format!(
            "{} ({:?}, {:?}; {})",
            i.name,
            i.backend,
            i.device_type,
            driver.trim()
        )
    }

    /// The backend in use, lower case (`vulkan`, `gl`, …), for file names and manifests.
    pub fn backend_name(&self) -> String {
        format!("{:?}", self.info.backend).to_ascii_lowercase()
    }

    /// Samples per pixel.
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// The readback buffers for `width`×`height` images, made when the size is new.
    fn ensure_readback(&mut self, width: u32, height: u32) -> Result<(), RenderError> {
        if width > self.max_side || height > self.max_side {
            return Err(RenderError::TooLarge {
                width,
                height,
                limit: self.max_side,
            });
        }
        if self
            .readback
            .as_ref()
            .is_some_and(|r| r.width == width && r.height == height)
        {
            return Ok(());
        }
        // Buffers of the old size still held by images are dropped when they come back.
        let (home, returned) = std::sync::mpsc::channel();
        self.readback = Some(Readback {
            width,
            height,
            free: Vec::new(),
            home,
            returned,
        });
        Ok(())
    }

    /// A readback buffer to copy a frame into: one that has come back, or a new one (as many
    /// as there are images in flight: two being drawn and those queued for encoding).
    fn take_readback(&mut self) -> wgpu::Buffer {
        let r = self
            .readback
            .as_mut()
            .expect("readback was made for this size");
        let size = padded_row(r.width) as u64 * r.height as u64;
        while let Ok(buffer) = r.returned.try_recv() {
            buffer.unmap();
            // One of the size before, collected after a frame of this size was submitted.
            if buffer.size() == size {
                r.free.push(buffer);
            }
        }
        r.free.pop().unwrap_or_else(|| {
            self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("readback"),
                size,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        })
    }

    /// Puts targets of `width`×`height` last in `targets`, made when that size is not among
    /// the last few used.
    fn use_targets(&mut self, width: u32, height: u32) {
        if let Some(i) = self
            .targets
            .iter()
            .position(|t| t.width == width && t.height == height)
        {
            let found = self.targets.remove(i);
            self.targets.push(found);
        } else {
            if self.targets.len() == TARGETS_KEPT {
                self.targets.remove(0);
            }
            let made = self.make_targets(width, height);
            self.targets.push(made);
        }
    }

    fn make_targets(&self, width: u32, height: u32) -> Targets {
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let texture = |label: &str, format, samples, usage| {
            self.device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let attachment = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let multisampled = (self.samples > 1).then(|| {
            texture("color msaa", COLOR_FORMAT, self.samples, attachment)
                .create_view(&Default::default())
        });
        let resolve = texture(
            "color",
            COLOR_FORMAT,
            1,
            attachment | wgpu::TextureUsages::COPY_SRC,
        );
        let resolve_view = resolve.create_view(&Default::default());
        let depth = texture("depth", DEPTH_FORMAT, self.samples, attachment)
            .create_view(&Default::default());
        Targets {
            width,
            height,
            multisampled,
            resolve,
            resolve_view,
            depth,
        }
    }

    /// Renders a frame to an RGBA8 image in memory.
    pub fn render(&mut self, frame: &Frame, width: u32, height: u32) -> Result<Image, RenderError> {
        let pending = self.submit(frame, width, height)?;
        self.collect(pending)
    }

    /// Submits a frame and returns without waiting for it: submit frame k + 1, then
    /// [`collect`](Self::collect) frame k, and the device works while the next frame is prepared.
    /// At most two frames may be pending at once.
    pub fn submit(
        &mut self,
        frame: &Frame,
        width: u32,
        height: u32,
    ) -> Result<PendingImage, RenderError> {
        self.ensure_readback(width, height)?;
        let view_proj = frame.view_projection(width as f32 / height as f32);

        let mut bounds = PixelBounds::default();
        let vertices = mesh_vertices(frame, view_proj, width, height, &mut bounds);
        // The overlay's lines are all "shown"; they follow the figure's in the same buffer.
        let overlay_proj = overlay_projection(width, height);
        let segments =
            segment_instances(frame, view_proj, overlay_proj, width, height, &mut bounds);
        rotviz_core::timings::time(rotviz_core::timings::Stage::Text, || {
            self.labels.prepare(
                &self.device,
                &self.queue,
                frame,
                view_proj,
                width,
                height,
                &mut bounds,
            )
        })?;
        // Software adapters pay for every pixel they clear, resolve and copy, and most of a
        // figure is background: the targets hold only the part of the image the frame can
        // touch, and the rest is filled in on readback.
        self.touched = bounds.rect(width, height);
        let crop = if self.crop {
            crop_size(self.touched, width, height)
        } else {
            PixelRect::full(width, height)
        };
        self.write_globals(
            frame,
            view_proj,
            overlay_proj,
            crop,
            width,
            height,
            !segments.overlay.is_empty(),
        );

        // Small per-frame buffers: creating them is cheaper than the bookkeeping to reuse them.
        let vertex_buffer = self.vertex_buffer("mesh", bytemuck::cast_slice(&vertices));
        let instance_buffer =
            self.vertex_buffer("segments", bytemuck::cast_slice(&segments.instances));

        let readback = self.take_readback();
        let clear = premultiplied_clear(frame.background);
        let a = frame.background.linear()[3];
        self.use_targets(crop.width, crop.height);
        let targets = self.targets.last().expect("targets were just put last");
        let mut encoder = self.device.create_command_encoder(&Default::default());
        let buffers = FrameBuffers {
            vertex: vertex_buffer,
            vertex_count: vertices.len() as u32,
            instance: instance_buffer,
            segments,
        };
        self.encode_pass(&mut encoder, targets, clear, crop, width, height, buffers)?;
        let padded_row = padded_row(crop.width);
        copy_to_readback(&mut encoder, &targets.resolve, &readback, crop, padded_row);
        let submission =
            rotviz_core::timings::time(rotviz_core::timings::Stage::QueueSubmit, || {
                self.queue.submit(Some(encoder.finish()))
            });
        let (sender, mapped) = std::sync::mpsc::channel();
        let copied = padded_row as u64 * crop.height as u64;
        readback
            .slice(..copied)
            .map_async(wgpu::MapMode::Read, move |result| {
                let _ = sender.send(result);
            });
        Ok(PendingImage {
            buffer: readback,
            padded_row,
            width,
            height,
            drawn: crop,
            transparent: a < 1.0,
            submission,
            mapped,
        })
    }

    /// The globals of the figure's pass (and of the overlay's, when it has lines): the whole
    /// image's projection and viewport, moved by whole pixels onto the crop's target (the
    /// pass's viewport), so every pixel is drawn as in the whole image.
    #[allow(clippy::too_many_arguments)]
    fn write_globals(
        &self,
        frame: &Frame,
        view_proj: glam::Mat4,
        overlay_proj: glam::Mat4,
        crop: PixelRect,
        width: u32,
        height: u32,
        overlay: bool,
    ) {
        let globals = Globals {
            view_proj: view_proj.to_cols_array_2d(),
            light: frame.light.extend(0.0).into(),
            viewport: [
                width as f32,
                height as f32,
                height as f32 / REFERENCE_HEIGHT,
                LINE_DEPTH_BIAS,
            ],
            origin: [crop.x as f32, crop.y as f32, 0.0, 0.0],
        };
        self.queue
            .write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
        if overlay {
            let overlay = Globals {
                view_proj: overlay_proj.to_cols_array_2d(),
                ..globals
            };
            self.queue
                .write_buffer(&self.overlay_globals, 0, bytemuck::bytes_of(&overlay));
        }
    }

    /// A vertex buffer holding `contents`, or none for nothing.
    fn vertex_buffer(&self, label: &str, contents: &[u8]) -> Option<wgpu::Buffer> {
        (!contents.is_empty()).then(|| {
            self.device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents,
                    usage: wgpu::BufferUsages::VERTEX,
                })
        })
    }

    /// The frame's one render pass into `targets` (the crop's): cleared, then the surfaces, the
    /// line passes, the overlay and the labels, drawn in the whole image's viewport moved onto
    /// the crop.
    #[allow(clippy::too_many_arguments)]
    fn encode_pass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &Targets,
        clear: wgpu::Color,
        crop: PixelRect,
        width: u32,
        height: u32,
        buffers: FrameBuffers,
    ) -> Result<(), RenderError> {
        let (view, resolve_target) = match &targets.multisampled {
            Some(ms) => (ms, Some(&targets.resolve_view)),
            None => (&targets.resolve_view, None),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("frame"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        // Outside the target's bounds, as WebGPU allows: the target is the crop.
        pass.set_viewport(
            -(crop.x as f32),
            -(crop.y as f32),
            width as f32,
            height as f32,
            0.0,
            1.0,
        );
        pass.set_bind_group(0, &self.bind_group, &[]);
        if let Some(buffer) = &buffers.vertex {
            pass.set_pipeline(&self.mesh_pipeline);
            pass.set_vertex_buffer(0, buffer.slice(..));
            pass.draw(0..buffers.vertex_count, 0..1);
        }
        if let Some(buffer) = &buffers.instance {
            self.draw_segments(&mut pass, buffer, buffers.segments);
        }
        self.labels.render(&mut pass)?;
        Ok(())
    }

    /// The line passes by depth test (visible, hidden, always), then the overlay's.
    fn draw_segments(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        buffer: &wgpu::Buffer,
        segments: Segments,
    ) {
        pass.set_vertex_buffer(0, buffer.slice(..));
        for (pipeline, range) in self.line_pipelines.iter().zip(segments.passes) {
            if !range.is_empty() {
                pass.set_pipeline(pipeline);
                pass.draw(0..6, range);
            }
        }
        if !segments.overlay.is_empty() {
            pass.set_bind_group(0, &self.overlay_bind_group, &[]);
            pass.set_pipeline(&self.line_pipelines[2]);
            pass.draw(0..6, segments.overlay);
        }
    }

    /// Waits for a submitted frame and reads its pixels back.
    pub fn collect(&mut self, pending: PendingImage) -> Result<Image, RenderError> {
        Ok(self.collect_drawn(pending)?.into_image())
    }

    /// Waits for a submitted frame and reads back the part that was drawn (in place, in its
    /// mapped buffer, where the buffer's rows are not padded); the whole image is made from it
    /// later ([`DrawnImage::into_image`]), on whichever thread needs it.
    pub fn collect_drawn(&mut self, pending: PendingImage) -> Result<DrawnImage, RenderError> {
        let PendingImage {
            buffer,
            padded_row,
            width,
            height,
            drawn,
            transparent,
            submission,
            mapped,
        } = pending;
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: Some(submission),
                timeout: None,
            })
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        mapped
            .recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let copied = padded_row as u64 * drawn.height as u64;
        let data = buffer
            .slice(..copied)
            .get_mapped_range()
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let row_bytes = drawn.width as usize * 4;
        let pixels = if padded_row as usize == row_bytes {
            // The rows as the buffer holds them: the image keeps the buffer mapped.
            DrawnPixels::Held(Box::new(MappedRows {
                view: Some(data),
                buffer: Some(buffer),
                home: self
                    .readback
                    .as_ref()
                    .expect("a frame was read back")
                    .home
                    .clone(),
            }))
        } else {
            let mut pixels = Vec::with_capacity(row_bytes * drawn.height as usize);
            for row in data.chunks(padded_row as usize).take(drawn.height as usize) {
                pixels.extend_from_slice(&row[..row_bytes]);
            }
            drop(data);
            // Home as every buffer comes back, mapped (its renderer unmaps it before reuse).
            if let Some(r) = self.readback.as_ref() {
                let _ = r.home.send(buffer);
            }
            DrawnPixels::Copied(pixels)
        };
        // A frame drawn after a validation error may be empty or partial: never hand it on.
        self.check_device()?;
        Ok(DrawnImage::new(width, height, drawn, pixels, transparent))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::CROP_STEP;

    /// A validation error outside any error scope becomes a `RenderError`, not a panic or a
    /// silently empty frame.
    #[test]
    fn device_errors_become_render_errors() {
        let renderer = Renderer::new(Backend::from_env().unwrap(), Some(1)).unwrap();
        assert!(renderer.check_device().is_ok());
        // MAP_READ may only be combined with COPY_DST: a validation error.
        let _bad = renderer.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("invalid on purpose"),
            size: 16,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::VERTEX,
            mapped_at_creation: false,
        });
        let e = renderer.check_device().unwrap_err();
        assert!(matches!(e, RenderError::Device(_)), "{e}");
        assert!(e.to_string().contains("invalid on purpose"), "{e}");
    }

    /// Drawing only the part of the image a frame can touch changes next to nothing: every
    /// preset, at several instants and sizes, against the whole-image drawing. Lines and text
    /// are the same pixels (the viewport moves by whole pixels); a face's edge may snap to the
    /// rasteriser's sub-pixel grid differently at a pixel or two, since the window coordinate
    /// is rounded once from the moved viewport. A bound that missed anything (a label's halo,
    /// an arrowhead, a line's anti-aliased edge, a caption) would lose many pixels here.
    #[test]
    fn drawing_the_touched_part_only_matches_drawing_the_whole_image() {
        let mut cropped = Renderer::new(Backend::from_env().unwrap(), Some(1)).unwrap();
        let mut whole = cropped.sibling();
        whole.crop = false;
        let mut smaller = 0;
        for preset in rotviz_core::scene::presets() {
            let scene = rotviz_core::scene::preset(preset.name).unwrap();
            let motion = scene.build_motion().unwrap();
            let figure = rotviz_core::figure::Figure::new(&scene, &motion);
            let end = scene.frame_times().duration;
            for (k, [w, h]) in [[640, 360], [1280, 720], [500, 500]]
                .into_iter()
                .enumerate()
            {
                let t = end * (k as f64 + 0.5) / 3.0;
                let frame = figure.frame(&motion, t);
                let a = cropped.render(&frame, w, h).unwrap();
                let b = whole.render(&frame, w, h).unwrap();
                let differ = a
                    .pixels
                    .chunks_exact(4)
                    .zip(b.pixels.chunks_exact(4))
                    .filter(|(p, q)| p != q)
                    .count();
                assert!(
                    differ <= 8,
                    "{} at t = {t} ({w}×{h}): {differ} pixels differ",
                    preset.name
                );
                let last = cropped.targets.last().unwrap();
                smaller += (last.width < w || last.height < h) as usize;
                // And tighter: outside the touched part (before rounding up), the whole
                // image's drawing is one colour, the background.
                let r = whole.touched;
                let inside = |x: u32, y: u32| {
                    (r.x..r.x + r.width).contains(&x) && (r.y..r.y + r.height).contains(&y)
                };
                let at = |x: u32, y: u32| &b.pixels[(y * w + x) as usize * 4..][..4];
                let mut background = None;
                for y in 0..h {
                    for x in (0..w).filter(|&x| !inside(x, y)) {
                        assert_eq!(
                            at(x, y),
                            *background.get_or_insert(at(x, y)),
                            "{} at t = {t} ({w}×{h}): ({x}, {y}) is drawn, outside {r:?}",
                            preset.name
                        );
                    }
                }
            }
        }
        // The test means something only where the crop is smaller than the image.
        assert!(smaller >= 20, "only {smaller} frames were cropped");
    }

    /// A label's halo drawn as one glyph covers what its eight shifted copies did: every
    /// preset with halos, at two sizes, against the copies drawn one over another. Only the
    /// rounding of eight blends against one differs, by a level or two where a halo's edge
    /// lies over a line or another label.
    #[test]
    fn a_halo_drawn_as_one_glyph_matches_its_eight_copies() {
        let mut one = Renderer::new(Backend::from_env().unwrap(), Some(1)).unwrap();
        let mut copies = one.sibling();
        copies.labels.halo_copies = true;
        let (mut haloed, mut changed) = (0, 0);
        for preset in rotviz_core::scene::presets() {
            let scene = rotviz_core::scene::preset(preset.name).unwrap();
            let motion = scene.build_motion().unwrap();
            let figure = rotviz_core::figure::Figure::new(&scene, &motion);
            let t = scene.frame_times().duration * 0.4;
            let frame = figure.frame(&motion, t);
            if frame.label_halo.is_none() || frame.labels.is_empty() {
                continue;
            }
            haloed += 1;
            for [w, h] in [[1280, 720], [640, 360]] {
                let a = one.render(&frame, w, h).unwrap();
                let b = copies.render(&frame, w, h).unwrap();
                let mut worst = 0;
                for (p, q) in a.pixels.iter().zip(&b.pixels) {
                    worst = worst.max(p.abs_diff(*q));
                    changed += usize::from(p != q);
                }
                assert!(
                    worst <= 2,
                    "{} ({w}×{h}): a channel differs by {worst}",
                    preset.name
                );
            }
        }
        assert!(haloed >= 5, "only {haloed} presets have halos");
        // The copies were drawn: rounding shows somewhere.
        assert!(changed > 0, "the two ways drew the same bytes");
    }

    /// Images read back keep their readback buffers mapped while they live, each its own, and
    /// give them back when dropped: held images keep their pixels, and once they are dropped
    /// their buffers are used again instead of new ones.
    #[test]
    fn readback_buffers_are_held_by_their_images_and_come_back() {
        let mut renderer = Renderer::new(Backend::from_env().unwrap(), Some(1)).unwrap();
        let scene = rotviz_core::scene::preset("euler-sweep").unwrap();
        let motion = scene.build_motion().unwrap();
        let figure = rotviz_core::figure::Figure::new(&scene, &motion);
        let end = scene.frame_times().duration;
        let frames: Vec<_> = (0..5)
            .map(|k| figure.frame(&motion, end * k as f64 / 5.0))
            .collect();
        let (w, h) = (1280, 720);
        // Held at once (submitted two ahead, as a sequence does).
        let mut held = Vec::new();
        let mut pending = std::collections::VecDeque::new();
        for frame in &frames {
            pending.push_back(renderer.submit(frame, w, h).unwrap());
            if pending.len() == 2 {
                held.push(
                    renderer
                        .collect_drawn(pending.pop_front().unwrap())
                        .unwrap(),
                );
            }
        }
        for p in pending {
            held.push(renderer.collect_drawn(p).unwrap());
        }
        assert!(
            held.iter().all(DrawnImage::is_held),
            "whole-step crops are read in place"
        );
        // Each still holds its own frame, drawn again one at a time.
        let mut again = renderer.sibling();
        for (image, frame) in held.iter().zip(&frames) {
            let fresh = again.render(frame, w, h).unwrap();
            assert!(image.clone().into_image().pixels == fresh.pixels);
        }
        drop(held);
        let before = renderer.readback.as_ref().unwrap().free.len();
        let _ = renderer.take_readback();
        let r = renderer.readback.as_ref().unwrap();
        assert_eq!(before, 0, "held images' buffers are not free");
        assert_eq!(r.free.len(), 4, "five came back, one taken again");
    }

    /// A frame collected after one of another size was submitted sends its buffer back to a
    /// renderer whose buffers are now of that other size: it is not used for them.
    #[test]
    fn readback_buffers_of_another_size_are_not_used_again() {
        let mut renderer = Renderer::new(Backend::from_env().unwrap(), Some(1)).unwrap();
        let mut again = renderer.sibling();
        let scene = rotviz_core::scene::preset("euler-sweep").unwrap();
        let motion = scene.build_motion().unwrap();
        let figure = rotviz_core::figure::Figure::new(&scene, &motion);
        let frame = figure.frame(&motion, 1.0);
        let small = renderer.submit(&frame, 640, 360).unwrap();
        let large = renderer.submit(&frame, 1280, 720).unwrap();
        // The small one back last, so that it would be the first taken.
        drop(renderer.collect_drawn(large).unwrap());
        drop(renderer.collect_drawn(small).unwrap());
        for _ in 0..3 {
            let image = renderer.render(&frame, 1280, 720).unwrap();
            assert!(image.pixels == again.render(&frame, 1280, 720).unwrap().pixels);
        }
    }

    #[test]
    fn crops_are_whole_steps_inside_the_image_and_hold_what_was_drawn() {
        let (w, h) = (1280, 720);
        for drawn in [
            PixelRect {
                x: 432,
                y: 39,
                width: 560,
                height: 531,
            },
            PixelRect {
                x: 1200,
                y: 700,
                width: 80,
                height: 20,
            },
            PixelRect {
                x: 0,
                y: 0,
                width: 1,
                height: 1,
            },
            PixelRect::full(w, h),
        ] {
            let crop = crop_size(drawn, w, h);
            assert!(
                crop.width.is_multiple_of(CROP_STEP) || crop.width == w,
                "{crop:?}"
            );
            assert!(
                crop.height.is_multiple_of(CROP_STEP) || crop.height == h,
                "{crop:?}"
            );
            assert!(
                crop.x + crop.width <= w && crop.y + crop.height <= h,
                "{crop:?}"
            );
            assert!(crop.x <= drawn.x && crop.y <= drawn.y, "{crop:?}");
            assert!(crop.x + crop.width >= drawn.x + drawn.width, "{crop:?}");
            assert!(crop.y + crop.height >= drawn.y + drawn.height, "{crop:?}");
        }
    }
}
