//! Which graphics API draws: `ROTVIZ_BACKEND`, `--backend`.

use std::str::FromStr;

use crate::RenderError;

/// Which graphics API to use (`ROTVIZ_BACKEND`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Backend {
    /// Vulkan, then GL.
    Auto,
    /// Vulkan (lavapipe without a GPU).
    Vulkan,
    /// OpenGL through EGL (llvmpipe without a GPU).
    Gl,
}

impl FromStr for Backend {
    type Err = RenderError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "" | "auto" => Ok(Backend::Auto),
            "vulkan" | "vk" => Ok(Backend::Vulkan),
            "gl" | "opengl" | "gles" => Ok(Backend::Gl),
            _ => Err(RenderError::UnknownBackend(s.to_string())),
        }
    }
}

impl Backend {
    /// From `ROTVIZ_BACKEND`, `auto` when unset.
    pub fn from_env() -> Result<Self, RenderError> {
        std::env::var("ROTVIZ_BACKEND").unwrap_or_default().parse()
    }
}

pub(crate) fn backends(choice: Backend) -> Vec<wgpu::Backends> {
    match choice {
        Backend::Auto => vec![wgpu::Backends::VULKAN, wgpu::Backends::GL],
        Backend::Vulkan => vec![wgpu::Backends::VULKAN],
        Backend::Gl => vec![wgpu::Backends::GL],
    }
}

/// Whether every adapter `choice` could open draws in software (Mesa's lavapipe or llvmpipe),
/// known before any device opens. On Linux a GPU is reached through a device node (a DRM
/// render node, or NVIDIA's own); without one only software adapters exist, which is known
/// without loading a driver. Otherwise the adapter `choice` would open is asked.
pub fn software_only(choice: Backend) -> bool {
    #[cfg(target_os = "linux")]
    {
        let has_node = |dir: &str, prefix: &str| {
            std::fs::read_dir(dir).is_ok_and(|entries| {
                entries
                    .flatten()
                    .any(|e| e.file_name().to_string_lossy().starts_with(prefix))
            })
        };
        if !has_node("/dev/dri", "renderD") && !has_node("/dev", "nvidia") {
            return true;
        }
    }
    backends(choice).into_iter().all(|backends| {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = backends;
        let instance = wgpu::Instance::new(desc);
        let options = wgpu::RequestAdapterOptions::default();
        match pollster::block_on(instance.request_adapter(&options)) {
            Ok(adapter) => adapter.get_info().device_type == wgpu::DeviceType::Cpu,
            Err(_) => true,
        }
    })
}
