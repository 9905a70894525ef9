//! The wgpu half of a conformance run: a batch uploaded once to the kernel's buffers,
//! then dispatched on each wgpu backend's pipeline (`crate::runner::Runner` drives it).

use super::kernel;
use super::{Gpu, GpuError, read_buffer};
use crate::backend::Backend;
use crate::shaders::WORKGROUP_SIZE;
use phongkit::layout::{Batch, GpuCase, GpuResult};

/// A storage buffer that is re-created only when a batch outgrows it.
struct Growable {
    label: &'static str,
    usage: wgpu::BufferUsages,
    buffer: Option<wgpu::Buffer>,
}

impl Growable {
    fn new(label: &'static str, usage: wgpu::BufferUsages) -> Self {
        Self {
            label,
            usage,
            buffer: None,
        }
    }

    /// A buffer of at least `size` bytes, and at least one element of the largest struct
    /// bound (an empty light array must still hold one `PhongSpotLight` for the binding).
    fn at_least(&mut self, gpu: &Gpu, size: u64) -> &wgpu::Buffer {
        let size = size.max(std::mem::size_of::<GpuCase>() as u64);
        if self.buffer.as_ref().is_none_or(|b| b.size() < size) {
            self.buffer = Some(gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size,
                usage: self.usage,
                mapped_at_creation: false,
            }));
        }
        self.buffer.as_ref().expect("just created")
    }

    fn upload(&mut self, gpu: &Gpu, bytes: &[u8]) -> &wgpu::Buffer {
        let buffer = self.at_least(gpu, bytes.len() as u64);
        if !bytes.is_empty() {
            gpu.queue.write_buffer(buffer, 0, bytes);
        }
        buffer
    }
}

/// The conformance kernel's bind group layout on one device, and the buffers every wgpu
/// backend's pipeline reads a batch from.
pub(crate) struct Dispatcher {
    gpu: Gpu,
    layout: wgpu::BindGroupLayout,
    inputs: [Growable; 4],
    results: Growable,
    readback: Growable,
}

/// A batch in the wgpu buffers, bound for the conformance kernel.
pub(crate) struct Uploaded {
    bind_group: wgpu::BindGroup,
    results: wgpu::Buffer,
    readback: wgpu::Buffer,
    result_bytes: u64,
    workgroups: u32,
}

impl Dispatcher {
    /// The buffers (empty until a batch is uploaded) and the layout on `gpu`.
    pub(crate) fn new(gpu: &Gpu) -> Dispatcher {
        let storage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST;
        Dispatcher {
            gpu: gpu.clone(),
            layout: kernel::bind_group_layout(gpu),
            inputs: [
                Growable::new("cases", storage),
                Growable::new("directional", storage),
                Growable::new("point", storage),
                Growable::new("spot", storage),
            ],
            results: Growable::new(
                "results",
                wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            ),
            readback: Growable::new(
                "readback",
                wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            ),
        }
    }

    /// The device.
    pub(crate) fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    /// The compute pipeline of the wgpu backend `backend` on `library`, on this layout.
    pub(crate) fn pipeline(
        &self,
        backend: Backend,
        library: &str,
    ) -> Result<wgpu::ComputePipeline, GpuError> {
        let pipeline = kernel::pipeline(&self.gpu, &self.layout, backend, library)?;
        self.gpu.take_uncaptured()?;
        Ok(pipeline)
    }

    /// The largest number of cases one batch may hold on this device.
    pub(crate) fn max_cases(&self) -> usize {
        max_cases(&self.gpu.limits)
    }

    /// Fails, naming the limit, when `batch` does not fit this device.
    pub(crate) fn check_limits(&self, batch: &Batch) -> Result<(), GpuError> {
        check_limits(&self.gpu.limits, batch)
    }

    /// Uploads `batch` (at least one case) and binds the buffers.
    pub(crate) fn upload(&mut self, batch: &Batch) -> Uploaded {
        let gpu = &self.gpu;
        let n = batch.cases.len();
        let params = gpu.buffer_with(
            "params",
            bytemuck::cast_slice(&[n as u32, 0, 0, 0]),
            wgpu::BufferUsages::UNIFORM,
        );
        let [cases, directional, point, spot] = &mut self.inputs;
        let cases = cases
            .upload(gpu, bytemuck::cast_slice(&batch.cases))
            .clone();
        let directional = directional
            .upload(gpu, bytemuck::cast_slice(&batch.directional))
            .clone();
        let point = point
            .upload(gpu, bytemuck::cast_slice(&batch.point))
            .clone();
        let spot = spot.upload(gpu, bytemuck::cast_slice(&batch.spot)).clone();
        let result_bytes = (n * std::mem::size_of::<GpuResult>()) as u64;
        let results = self.results.at_least(gpu, result_bytes).clone();
        let readback = self.readback.at_least(gpu, result_bytes).clone();
        let bind_group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("conformance"),
            layout: &self.layout,
            entries: &[
                params.as_entire_binding(),
                cases.as_entire_binding(),
                directional.as_entire_binding(),
                point.as_entire_binding(),
                spot.as_entire_binding(),
                results.as_entire_binding(),
            ]
            .into_iter()
            .enumerate()
            .map(|(i, resource)| wgpu::BindGroupEntry {
                binding: i as u32,
                resource,
            })
            .collect::<Vec<_>>(),
        });
        Uploaded {
            bind_group,
            results,
            readback,
            result_bytes,
            workgroups: (n as u32).div_ceil(WORKGROUP_SIZE),
        }
    }

    /// Runs `pipeline` on the uploaded batch and reads the results back.
    pub(crate) fn dispatch(
        &self,
        pipeline: &wgpu::ComputePipeline,
        u: &Uploaded,
    ) -> Result<Vec<GpuResult>, GpuError> {
        let gpu = &self.gpu;
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &u.bind_group, &[]);
            pass.dispatch_workgroups(u.workgroups, 1, 1);
        }
        encoder.copy_buffer_to_buffer(&u.results, 0, &u.readback, 0, u.result_bytes);
        gpu.queue.submit([encoder.finish()]);
        let values = read_buffer(&gpu.device, &u.readback, u.result_bytes)?;
        gpu.take_uncaptured()?;
        Ok(values)
    }
}

/// The largest number of cases one batch may hold on a device with `limits`: one
/// dispatch's workgroups, and the cases one storage binding holds.
fn max_cases(limits: &wgpu::Limits) -> usize {
    let by_dispatch = limits.max_compute_workgroups_per_dimension as u64 * WORKGROUP_SIZE as u64;
    let by_binding = limits.max_storage_buffer_binding_size / std::mem::size_of::<GpuCase>() as u64;
    by_dispatch.min(by_binding) as usize
}

/// Fails, naming the limit, when `batch` does not fit a device with `limits`. Callers
/// split their cases into batches of at most [`max_cases`] (as `eval` and `conform` do).
fn check_limits(limits: &wgpu::Limits, batch: &Batch) -> Result<(), GpuError> {
    if batch.cases.len() > max_cases(limits) {
        return Err(GpuError::Limit(format!(
            "{} cases in one batch, the device takes at most {} \
             (max_compute_workgroups_per_dimension and max_storage_buffer_binding_size)",
            batch.cases.len(),
            max_cases(limits)
        )));
    }
    let max = limits.max_storage_buffer_binding_size;
    for (name, bytes) in [
        (
            "directional lights",
            std::mem::size_of_val(batch.directional.as_slice()),
        ),
        (
            "point lights",
            std::mem::size_of_val(batch.point.as_slice()),
        ),
        ("spot lights", std::mem::size_of_val(batch.spot.as_slice())),
    ] {
        if bytes as u64 > max {
            return Err(GpuError::Limit(format!(
                "{bytes} bytes of {name} in one batch, max_storage_buffer_binding_size is {max}"
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use phongkit::layout::GpuPointLight;

    fn small() -> wgpu::Limits {
        wgpu::Limits {
            max_compute_workgroups_per_dimension: 2,
            max_storage_buffer_binding_size: 1024,
            ..wgpu::Limits::default()
        }
    }

    #[test]
    fn batches_beyond_the_limits_are_refused_naming_the_limit() {
        let limits = small();
        // 1024 bytes hold 8 cases of 128 bytes; 2 workgroups would take 128.
        assert_eq!(max_cases(&limits), 8);
        let mut batch = Batch {
            cases: vec![GpuCase::default(); 8],
            ..Batch::default()
        };
        check_limits(&limits, &batch).unwrap();
        batch.cases.push(GpuCase::default());
        let e = check_limits(&limits, &batch).unwrap_err().to_string();
        assert!(e.contains("9 cases") && e.contains("at most 8"), "{e}");
        batch.cases.truncate(1);
        batch.point = vec![GpuPointLight::default(); 17];
        let e = check_limits(&limits, &batch).unwrap_err().to_string();
        assert!(
            e.contains("point lights") && e.contains("max_storage_buffer_binding_size"),
            "{e}"
        );
    }
}
