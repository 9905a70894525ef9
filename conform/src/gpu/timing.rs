//! One compute dispatch timed on the GPU itself: timestamp queries written at the start
//! and end of its pass, resolved and read back as a duration.

use std::time::Duration;

use super::{Gpu, GpuError, read_buffer};

/// Dispatches `pipeline` with `bind_group` over `workgroups` (x) and waits for it. Returns
/// the pass's GPU time from timestamp queries, or `None` on a device without
/// `TIMESTAMP_QUERY` (the dispatch still runs).
pub(crate) fn timed_dispatch(
    gpu: &Gpu,
    label: &str,
    pipeline: &wgpu::ComputePipeline,
    bind_group: &wgpu::BindGroup,
    workgroups: u32,
) -> Result<Option<Duration>, GpuError> {
    let device = &gpu.device;
    let timed = device.features().contains(wgpu::Features::TIMESTAMP_QUERY);
    let queries = timed.then(|| {
        device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("timestamps"),
            ty: wgpu::QueryType::Timestamp,
            count: 2,
        })
    });
    let buffer = |label: &str, usage: wgpu::BufferUsages| {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: 16,
            usage,
            mapped_at_creation: false,
        })
    };
    let resolve = buffer(
        "timestamps",
        wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
    );
    let stamps = buffer(
        "timestamps read-back",
        wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
    );
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some(label),
            timestamp_writes: queries.as_ref().map(|q| wgpu::ComputePassTimestampWrites {
                query_set: q,
                beginning_of_pass_write_index: Some(0),
                end_of_pass_write_index: Some(1),
            }),
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, bind_group, &[]);
        pass.dispatch_workgroups(workgroups, 1, 1);
    }
    if let Some(q) = &queries {
        encoder.resolve_query_set(q, 0..2, &resolve, 0);
        encoder.copy_buffer_to_buffer(&resolve, 0, &stamps, 0, 16);
    }
    gpu.queue.submit([encoder.finish()]);
    if queries.is_none() {
        return Ok(None);
    }
    let t: Vec<u64> = read_buffer(device, &stamps, 16)?;
    let ticks = t[1].saturating_sub(t[0]) as f64 * f64::from(gpu.queue.get_timestamp_period());
    Ok(Some(Duration::from_nanos(ticks as u64)))
}
