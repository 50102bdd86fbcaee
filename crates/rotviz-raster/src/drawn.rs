//! A frame's rows as read back: kept in the mapped readback buffer until the image is dropped
//! (the buffer then returns to its renderer).

use rotviz_core::image::HeldRows;

/// A mapped readback buffer's rows; dropped, the buffer goes back to its renderer, which
/// unmaps it (on its own thread, as GL needs) before using it again.
pub(crate) struct MappedRows {
    pub(crate) view: Option<wgpu::BufferView>,
    pub(crate) buffer: Option<wgpu::Buffer>,
    pub(crate) home: std::sync::mpsc::Sender<wgpu::Buffer>,
}

impl Drop for MappedRows {
    fn drop(&mut self) {
        drop(self.view.take());
        if let Some(buffer) = self.buffer.take() {
            // A renderer that is gone (or has moved on to another size) lets it drop.
            let _ = self.home.send(buffer);
        }
    }
}

impl HeldRows for MappedRows {
    fn rows(&self) -> &[u8] {
        self.view.as_deref().expect("mapped until dropped")
    }
}
