//! Reading results back from the GPU: buffers as plain data, textures as tightly packed
//! rows. Both take a bare device and queue, so any wgpu program (the examples' GL device
//! included) can use them.

use super::GpuError;

/// Maps the first `bytes` of `buffer` (which has `MAP_READ`) and copies them out as `T`s.
pub fn read_buffer<T: bytemuck::Pod>(
    device: &wgpu::Device,
    buffer: &wgpu::Buffer,
    bytes: u64,
) -> Result<Vec<T>, GpuError> {
    let slice = buffer.slice(0..bytes);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| GpuError::Run(format!("waiting for the GPU: {e}")))?;
    rx.recv()
        .map_err(|_| GpuError::Run("the buffer map callback never ran".into()))?
        .map_err(|e| GpuError::Run(format!("mapping the results: {e}")))?;
    let values = {
        let view = slice
            .get_mapped_range()
            .map_err(|e| GpuError::Run(format!("reading the mapped results: {e}")))?;
        bytemuck::pod_collect_to_vec::<u8, T>(&view)
    };
    buffer.unmap();
    Ok(values)
}

/// Copies a 2-D texture (with `COPY_SRC`) into a buffer and returns its texels row by
/// row from the top, without wgpu's 256-byte row padding.
pub fn read_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Result<Vec<u8>, GpuError> {
    let texel = texture.format().block_copy_size(None).ok_or_else(|| {
        GpuError::Run(format!(
            "{:?} cannot be copied texel by texel",
            texture.format()
        ))
    })?;
    let (width, height) = (texture.width(), texture.height());
    let row = width * texel;
    let padded_row = row.next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
    let bytes = u64::from(padded_row) * u64::from(height);
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("texture readback"),
        size: bytes,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("texture readback"),
    });
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded_row),
                rows_per_image: None,
            },
        },
        texture.size(),
    );
    queue.submit([encoder.finish()]);
    let padded: Vec<u8> = read_buffer(device, &buffer, bytes)?;
    Ok(padded
        .chunks_exact(padded_row as usize)
        .flat_map(|r| &r[..row as usize])
        .copied()
        .collect())
}
