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
