//! Which backend draws raster frames: wgpu's (a GPU, or Mesa's software Vulkan and GL) or the
//! CPU rasteriser of the vector drawing. The pipeline picks; the loops that draw frames see one
//! [`Renderer`] with the same calls either way.

use std::str::FromStr;

use rotviz_core::figure::Frame;
use rotviz_raster::{DrawnImage, Image, RenderError};

/// What draws raster frames (`--backend`, `ROTVIZ_BACKEND`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Backend {
    /// The CPU rasteriser where no GPU is reached (software adapters only: it draws the same
    /// figure faster), else Vulkan, then GL; the CPU again where neither opens.
    Auto,
    /// Vulkan (lavapipe without a GPU).
    Vulkan,
    /// OpenGL through EGL (llvmpipe without a GPU).
    Gl,
    /// The CPU rasteriser (tiny-skia): no graphics adapter at all.
    Cpu,
}

impl FromStr for Backend {
    type Err = RenderError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "" | "auto" => Ok(Backend::Auto),
            "vulkan" | "vk" => Ok(Backend::Vulkan),
            "gl" | "opengl" | "gles" => Ok(Backend::Gl),
            "cpu" => Ok(Backend::Cpu),
            _ => Err(RenderError::UnknownBackend(s.to_string())),
        }
    }
}

impl Backend {
    /// From `ROTVIZ_BACKEND`, `auto` when unset.
    pub fn from_env() -> Result<Self, RenderError> {
        std::env::var("ROTVIZ_BACKEND").unwrap_or_default().parse()
    }

    fn api(self) -> Option<rotviz_raster::Backend> {
        match self {
            Backend::Auto => Some(rotviz_raster::Backend::Auto),
            Backend::Vulkan => Some(rotviz_raster::Backend::Vulkan),
            Backend::Gl => Some(rotviz_raster::Backend::Gl),
            Backend::Cpu => None,
        }
    }
}

/// One drawer of raster frames (a few kept a process; their size does not matter).
#[allow(clippy::large_enum_variant)]
pub(crate) enum Renderer {
    Gpu(rotviz_raster::Renderer),
    Cpu(rotviz_cpu::Renderer),
}

/// A frame handed to the drawer whose pixels are not taken yet (the CPU's are drawn already).
pub(crate) enum PendingImage {
    Gpu(rotviz_raster::PendingImage),
    Cpu(DrawnImage),
}

/// A second drawer to open on another thread.
pub(crate) enum AnotherDevice {
    Gpu(rotviz_raster::AnotherDevice),
    Cpu,
}

impl AnotherDevice {
    pub fn open(self) -> Option<Renderer> {
        match self {
            AnotherDevice::Gpu(device) => device.open().map(Renderer::Gpu),
            AnotherDevice::Cpu => Some(Renderer::Cpu(rotviz_cpu::Renderer::new())),
        }
    }
}

impl Renderer {
    pub fn new(backend: Backend, samples: Option<u32>) -> Result<Self, RenderError> {
        // Measured: on the 2-core machine without a GPU the Euler sweep's 120 frames took
        // 0.26 s on the CPU against 0.37 s on lavapipe and 0.45 s on llvmpipe (README).
        if backend == Backend::Auto && rotviz_raster::software_only(rotviz_raster::Backend::Auto) {
            return Ok(Renderer::Cpu(rotviz_cpu::Renderer::new()));
        }
        match backend.api() {
            None => Ok(Renderer::Cpu(rotviz_cpu::Renderer::new())),
            Some(api) => match rotviz_raster::Renderer::new(api, samples) {
                Ok(gpu) => Ok(Renderer::Gpu(gpu)),
                // Without any adapter the figure is still drawn, on the CPU.
                Err(RenderError::NoAdapter { .. }) if backend == Backend::Auto => {
                    Ok(Renderer::Cpu(rotviz_cpu::Renderer::new()))
                }
                Err(e) => Err(e),
            },
        }
    }

    pub fn submit(
        &mut self,
        frame: &Frame,
        width: u32,
        height: u32,
    ) -> Result<PendingImage, RenderError> {
        match self {
            Renderer::Gpu(r) => r.submit(frame, width, height).map(PendingImage::Gpu),
            Renderer::Cpu(r) => Ok(PendingImage::Cpu(r.draw(frame, width, height))),
        }
    }

    pub fn collect(&mut self, pending: PendingImage) -> Result<Image, RenderError> {
        self.collect_drawn(pending).map(DrawnImage::into_image)
    }

    pub fn collect_drawn(&mut self, pending: PendingImage) -> Result<DrawnImage, RenderError> {
        match (self, pending) {
            (Renderer::Gpu(r), PendingImage::Gpu(p)) => r.collect_drawn(p),
            (_, PendingImage::Cpu(image)) => Ok(image),
            (Renderer::Cpu(_), PendingImage::Gpu(_)) => {
                unreachable!("a frame is collected by the drawer it was submitted to")
            }
        }
    }

    pub fn render(&mut self, frame: &Frame, width: u32, height: u32) -> Result<Image, RenderError> {
        match self {
            Renderer::Gpu(r) => r.render(frame, width, height),
            Renderer::Cpu(r) => Ok(r.render(frame, width, height)),
        }
    }

    /// A second drawer for another thread, where one draws as fast again: a software
    /// adapter's second device, or a second CPU rasteriser.
    pub fn another_device(&self) -> Option<AnotherDevice> {
        match self {
            Renderer::Gpu(r) => r.another_device().map(AnotherDevice::Gpu),
            Renderer::Cpu(_) => Some(AnotherDevice::Cpu),
        }
    }

    pub fn sibling(&self) -> Self {
        match self {
            Renderer::Gpu(r) => Renderer::Gpu(r.sibling()),
            Renderer::Cpu(_) => Renderer::Cpu(rotviz_cpu::Renderer::new()),
        }
    }

    /// The CPU rasteriser anti-aliases by coverage, whatever the sample count.
    pub fn with_samples(&self, samples: u32) -> Self {
        match self {
            Renderer::Gpu(r) => Renderer::Gpu(r.with_samples(samples)),
            Renderer::Cpu(_) => Renderer::Cpu(rotviz_cpu::Renderer::new()),
        }
    }

    pub fn adapter_description(&self) -> String {
        match self {
            Renderer::Gpu(r) => r.adapter_description(),
            Renderer::Cpu(_) => rotviz_cpu::Renderer::description(),
        }
    }

    pub fn backend_name(&self) -> String {
        match self {
            Renderer::Gpu(r) => r.backend_name(),
            Renderer::Cpu(_) => "cpu".to_string(),
        }
    }

    pub fn samples(&self) -> u32 {
        match self {
            Renderer::Gpu(r) => r.samples(),
            Renderer::Cpu(_) => 1,
        }
    }
}
