//! rotviz's front door: a scene and a request, drawn frame by frame by a backend (the wgpu
//! raster or the vector one) into a sink (a folder, a file, standard output, memory).

pub mod job;
pub mod request;
pub mod shard;
