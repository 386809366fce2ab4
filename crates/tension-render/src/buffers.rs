//! GPU buffers kept between frames and grown (to the next power of two) only when a frame needs
//! more room, so a steady animation costs an upload per frame, not an allocation.

use crate::error::RenderError;

/// A GPU buffer of one usage that is reused while it is large enough.
pub(crate) struct GrowBuffer {
    label: &'static str,
    usage: wgpu::BufferUsages,
    buffer: wgpu::Buffer,
}

impl GrowBuffer {
    const MIN_BYTES: u64 = 256;

    pub(crate) fn new(device: &wgpu::Device, label: &'static str, usage: wgpu::BufferUsages) -> Self {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        Self {
            label,
            usage,
            buffer: Self::create(device, label, usage, Self::MIN_BYTES),
        }
    }

    fn create(device: &wgpu::Device, label: &'static str, usage: wgpu::BufferUsages, size: u64) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage,
            mapped_at_creation: false,
        })
    }

    /// Uploads `bytes` to the start of the buffer, replacing it with a larger one first if needed.
    pub(crate) fn upload(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        bytes: &[u8],
    ) -> Result<(), RenderError> {
        if bytes.is_empty() {
            return Ok(());
        }
        // write_buffer wants a multiple of 4 bytes; every record here is made of f32/u32.
        let needed = bytes.len() as u64;
        if needed > self.buffer.size() {
            let max = device.limits().max_buffer_size;
            let size = needed.next_power_of_two().max(Self::MIN_BYTES);
            let size = if size > max { needed } else { size };
            if size > max {
                return Err(RenderError::TooLarge {
                    what: self.label,
                    needed,
                    max,
                });
            }
            self.buffer = Self::create(device, self.label, self.usage, size);
        }
        queue.write_buffer(&self.buffer, 0, bytes);
        Ok(())
    }

    /// The buffer (valid for the bytes last uploaded).
    pub(crate) fn buffer(&self) -> &wgpu::Buffer {
        &self.buffer
    }
}
