//! Uploads a batch of cases once and dispatches it on each backend's pipeline.

use std::time::{Duration, Instant};

use super::kernel::{self, Backend, WORKGROUP_SIZE};
use super::{Gpu, GpuError, read_buffer};
use phongkit::layout::{GpuCase, GpuDirectionalLight, GpuPointLight, GpuResult, GpuSpotLight};
use phongkit::scene::{Fragment, Lights};

/// Cases packed for the GPU: each case names its lights by offset and count into the
/// three light arrays.
#[derive(Clone, Debug, Default)]
pub struct Batch {
    /// One entry per case.
    pub cases: Vec<GpuCase>,
    /// Directional lights of all cases.
    pub directional: Vec<GpuDirectionalLight>,
    /// Point lights of all cases.
    pub point: Vec<GpuPointLight>,
    /// Spot lights of all cases.
    pub spot: Vec<GpuSpotLight>,
}

impl Batch {
    /// Appends `lights` to the light arrays and returns their offsets.
    pub fn push_lights(&mut self, lights: &Lights) -> [u32; 3] {
        let offsets = [
            self.directional.len() as u32,
            self.point.len() as u32,
            self.spot.len() as u32,
        ];
        self.directional
            .extend(lights.directional.iter().map(GpuDirectionalLight::from));
        self.point
            .extend(lights.point.iter().map(GpuPointLight::from));
        self.spot.extend(lights.spot.iter().map(GpuSpotLight::from));
        offsets
    }

    /// The fragments of a scene as cases that share the scene's lights.
    pub fn from_fragments(lights: &Lights, fragments: &[Fragment]) -> Batch {
        let mut batch = Batch::default();
        let offsets = batch.push_lights(lights);
        batch.cases = fragments
            .iter()
            .map(|f| GpuCase::new(f, lights, offsets))
            .collect();
        batch
    }
}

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

/// The conformance kernel on a set of backends, with its buffers.
pub struct Runner {
    gpu: Gpu,
    layout: wgpu::BindGroupLayout,
    pipelines: Vec<(Backend, Pipeline)>,
    inputs: [Growable; 4],
    results: Growable,
    readback: Growable,
}

/// How one backend runs: a wgpu compute pipeline, or raw OpenGL.
enum Pipeline {
    Wgpu(wgpu::ComputePipeline),
    Gl(Box<crate::gl::compute::ComputeRunner>),
    GlFragment(Box<crate::gl::fragment::FragmentRunner>),
}

impl Pipeline {
    /// The OpenGL context's description and case limit, for the raw-GL backends.
    fn gl(&self) -> Option<(String, usize)> {
        match self {
            Pipeline::Wgpu(_) => None,
            Pipeline::Gl(r) => Some((r.describe(), r.max_cases())),
            Pipeline::GlFragment(r) => Some((r.describe(), r.max_cases())),
        }
    }
}

/// One backend's results for a batch and the time the dispatch and read-back took.
#[derive(Clone, Debug)]
pub struct BackendResults {
    /// The backend.
    pub backend: Backend,
    /// One result per case, in batch order.
    pub results: Vec<GpuResult>,
    /// Dispatch and read-back.
    pub time: Duration,
}

impl Runner {
    /// Builds the kernel for each of `backends` on `gpu` (the gl backends open their own
    /// OpenGL context).
    ///
    /// ```
    /// use phongkit_conform::conformance::{cases::random_case, run::pack};
    /// use phongkit_conform::gpu::{Backend, Gpu, Runner};
    /// use phongkit::reference::interval;
    ///
    /// let cases: Vec<_> = (0..64).map(|i| random_case(7, i)).collect();
    /// let gpu = Gpu::lavapipe().unwrap(); // or your own: Gpu::from_device(&device, &queue)
    /// let mut runner = Runner::new(&gpu, &[Backend::Wgsl, Backend::Spirv]).unwrap();
    /// for backend in runner.run(&pack(&cases)).unwrap() {
    ///     for (case, r) in cases.iter().zip(&backend.results) {
    ///         let bounds = interval::shade_unclamped(&case.lights, &case.fragment).to_array();
    ///         for ch in 0..3 {
    ///             assert!(bounds[ch].contains(f64::from(r.unclamped[ch])), "{:?}", backend.backend);
    ///         }
    ///     }
    /// }
    /// ```
    pub fn new(gpu: &Gpu, backends: &[Backend]) -> Result<Runner, GpuError> {
        Runner::with_library(gpu, backends, phongkit::WGSL)
    }

    /// Builds the kernel around another WGSL library with the same public functions (a
    /// variant, or a deliberately broken copy in a mutation test). Only the `wgsl` and
    /// `spirv` backends take it.
    pub fn with_library(
        gpu: &Gpu,
        backends: &[Backend],
        library: &str,
    ) -> Result<Runner, GpuError> {
        let layout = kernel::bind_group_layout(gpu);
        let pipelines = backends
            .iter()
            .map(|&b| {
                if b.is_gl() && library != phongkit::WGSL {
                    return Err(GpuError::Shader {
                        backend: b.name(),
                        message:
                            "the gl backends run the committed glsl/ includes, not another library"
                                .into(),
                    });
                }
                use crate::gl::fragment::{FragmentRunner, Version};
                let p = match b {
                    Backend::Gl => {
                        Pipeline::Gl(Box::new(crate::gl::compute::ComputeRunner::new()?))
                    }
                    Backend::Gl330 => {
                        Pipeline::GlFragment(Box::new(FragmentRunner::new(Version::Core330)?))
                    }
                    Backend::Gl300es => {
                        Pipeline::GlFragment(Box::new(FragmentRunner::new(Version::Es300)?))
                    }
                    _ => Pipeline::Wgpu(kernel::pipeline(gpu, &layout, b, library)?),
                };
                Ok((b, p))
            })
            .collect::<Result<_, GpuError>>()?;
        gpu.take_uncaptured()?;
        let storage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST;
        Ok(Runner {
            gpu: gpu.clone(),
            layout,
            pipelines,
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
        })
    }

    /// The adapter and driver this runner uses.
    pub fn describe(&self) -> String {
        let mut d = self.gpu.describe();
        for (b, p) in &self.pipelines {
            if let Some((gl, _)) = p.gl() {
                d.push_str(&format!("; {}: {gl}", b.name()));
            }
        }
        d
    }

    /// The largest number of cases one batch may hold on this device (and on the OpenGL
    /// context of the `gl` backend).
    pub fn max_cases(&self) -> usize {
        self.pipelines
            .iter()
            .filter_map(|(_, p)| p.gl().map(|(_, max)| max))
            .fold(max_cases(&self.gpu.limits), usize::min)
    }

    fn check_limits(&self, batch: &Batch) -> Result<(), GpuError> {
        check_limits(&self.gpu.limits, batch)
    }

    /// Runs `batch` on every backend of this runner, in order.
    pub fn run(&mut self, batch: &Batch) -> Result<Vec<BackendResults>, GpuError> {
        self.check_limits(batch)?;
        let n = batch.cases.len();
        if n == 0 {
            return Ok(self
                .pipelines
                .iter()
                .map(|(b, _)| BackendResults {
                    backend: *b,
                    results: Vec::new(),
                    time: Duration::ZERO,
                })
                .collect());
        }
        // The wgpu buffers, only when a wgpu pipeline will read them.
        let uploaded = self
            .pipelines
            .iter()
            .any(|(_, p)| matches!(p, Pipeline::Wgpu(_)))
            .then(|| self.upload(batch));
        let mut out = Vec::with_capacity(self.pipelines.len());
        for (backend, pipeline) in &self.pipelines {
            let start = Instant::now();
            let results = match (pipeline, &uploaded) {
                (Pipeline::Wgpu(p), Some(u)) => self.dispatch(p, u)?,
                (Pipeline::Wgpu(_), None) => unreachable!("uploaded for every wgpu pipeline"),
                (Pipeline::Gl(gl), _) => gl.run(batch)?,
                (Pipeline::GlFragment(gl), _) => gl.run(batch)?,
            };
            out.push(BackendResults {
                backend: *backend,
                results,
                time: start.elapsed(),
            });
        }
        Ok(out)
    }
}

/// A batch in the wgpu buffers, bound for the conformance kernel.
struct Uploaded {
    bind_group: wgpu::BindGroup,
    results: wgpu::Buffer,
    readback: wgpu::Buffer,
    result_bytes: u64,
    workgroups: u32,
}

impl Runner {
    /// Uploads `batch` (at least one case) and binds the buffers.
    fn upload(&mut self, batch: &Batch) -> Uploaded {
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
    fn dispatch(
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
pub fn max_cases(limits: &wgpu::Limits) -> usize {
    let by_dispatch = limits.max_compute_workgroups_per_dimension as u64 * WORKGROUP_SIZE as u64;
    let by_binding = limits.max_storage_buffer_binding_size / std::mem::size_of::<GpuCase>() as u64;
    by_dispatch.min(by_binding) as usize
}

/// Fails, naming the limit, when `batch` does not fit a device with `limits`. Callers
/// split their cases into batches of at most [`max_cases`] (as `eval` and `conform` do).
pub fn check_limits(limits: &wgpu::Limits, batch: &Batch) -> Result<(), GpuError> {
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
