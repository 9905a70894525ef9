//! Scene shaders on the GPU: the compute stage of a (specialised or generic) scene shader,
//! dispatched over a list of fragments, optionally timed with timestamp queries.

use std::borrow::Cow;
use std::time::Duration;

use super::{Gpu, GpuError};
use phongkit::export::{self, Exported, Target};
use phongkit::layout::GpuFragment;
use phongkit::scene::{Fragment, Lights, Material};
use phongkit::specialise::{
    PipelineCounts, SceneFeatures, Stage, WORKGROUP_SIZE, is_storage, light_bindings,
    material_binding, range_bindings,
};

/// A scene shader's compute pipeline.
pub struct SceneKernel {
    gpu: Gpu,
    /// The shader's features: its bindings and array sizes.
    features: SceneFeatures,
    /// The lights its pipeline takes: `features`, or with counts fixed by
    /// [`PipelineCounts`].
    admits: SceneFeatures,
    /// The group-0 bindings the shader declares: the buffers it is given.
    bindings: Vec<u32>,
    pipeline: wgpu::ComputePipeline,
}

/// What a timed dispatch series returns.
#[derive(Clone, Debug)]
pub struct TimedColors {
    /// The colours of the last dispatch (rgb, alpha 1), one per fragment.
    pub colors: Vec<[f32; 4]>,
    /// The GPU time of each dispatch (empty without timestamp queries).
    pub times: Vec<Duration>,
}

/// A scene kernel's shader that did not translate or compile.
fn shader_error(message: String) -> GpuError {
    GpuError::Shader {
        backend: "scene",
        message,
    }
}

/// The compute scene shader for `features` as WGSL text.
fn compute_wgsl(features: &SceneFeatures) -> Result<String, GpuError> {
    match export::scene_shader(features, Target::Wgsl, Stage::Compute) {
        Ok(Exported::Text(wgsl)) => Ok(wgsl),
        Ok(Exported::Spirv(_)) => Err(shader_error("the WGSL target returned binary".into())),
        Err(e) => Err(e.into()),
    }
}

/// The buffers of the light bindings of `stage`'s scene shader ([`light_bindings`]: 0,
/// and 2, 3 and 4 or in the compute stage one block at 2) on `gpu`: uniform buffers, which
/// may also be bound as read-only storage where `stage` reads them so
/// ([`phongkit::specialise::is_storage`]).
pub fn scene_buffers(
    gpu: &Gpu,
    features: &SceneFeatures,
    stage: Stage,
    lights: &Lights,
) -> Vec<(u32, wgpu::Buffer)> {
    let uniform = wgpu::BufferUsages::UNIFORM;
    light_bindings(features, stage, lights)
        .into_iter()
        .map(|b| {
            let usage = if is_storage(b.binding, stage) {
                uniform | wgpu::BufferUsages::STORAGE
            } else {
                uniform
            };
            (b.binding, gpu.buffer_with(b.block, &b.bytes, usage))
        })
        .collect()
}

/// The bind group layout entries (group 0) of the scene shader for `features` in `stage`:
/// what `layout: None` derives, for hosts that build their pipeline layouts themselves.
/// Each entry is visible to `stage`'s shader stage; a render pipeline of
/// [`Stage::Vertex`] and [`Stage::Fragment`] takes the entries of both (binding 11 is the
/// vertex stage's, the rest the fragment stage's).
///
/// ```
/// use phongkit_conform::gpu::scene_bind_group_layout_entries;
/// use phongkit::specialise::{SceneFeatures, Stage};
///
/// let entries = scene_bind_group_layout_entries(&SceneFeatures::GENERIC, Stage::Compute);
/// let bindings: Vec<u32> = entries.iter().map(|e| e.binding).collect();
/// assert_eq!(bindings, [0, 1, 2, 5, 6, 12]);
/// ```
pub fn scene_bind_group_layout_entries(
    features: &SceneFeatures,
    stage: Stage,
) -> Vec<wgpu::BindGroupLayoutEntry> {
    let visibility = match stage {
        Stage::Compute => wgpu::ShaderStages::COMPUTE,
        Stage::Vertex => wgpu::ShaderStages::VERTEX,
        Stage::Fragment | Stage::Render => wgpu::ShaderStages::FRAGMENT,
    };
    let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    };
    let uniform = wgpu::BufferBindingType::Uniform;
    let read = wgpu::BufferBindingType::Storage { read_only: true };
    if stage == Stage::Vertex {
        return vec![entry(11, uniform)];
    }
    let space = |binding| {
        if is_storage(binding, stage) {
            read
        } else {
            uniform
        }
    };
    let f = features;
    // The light bindings are those `light_bindings` fills (their bytes do not matter here).
    let mut entries: Vec<_> = light_bindings(f, stage, &Lights::default())
        .iter()
        .map(|b| entry(b.binding, space(b.binding)))
        .collect();
    entries.push(entry(1, space(1)));
    if stage == Stage::Compute {
        entries.push(entry(5, read));
        entries.push(entry(
            6,
            wgpu::BufferBindingType::Storage { read_only: false },
        ));
    }
    if f.light_range {
        for (count, binding) in [(f.point, 7), (f.spot, 8)] {
            if count.present() {
                entries.push(entry(binding, read));
            }
        }
    }
    if stage == Stage::Render {
        entries.push(entry(9, uniform));
        entries.push(entry(10, read));
    }
    entries.sort_by_key(|e| e.binding);
    entries
}

impl SceneKernel {
    /// Builds the compute scene shader for `features` (naga's compacted WGSL, compiled by
    /// wgpu).
    ///
    /// ```
    /// use glam::Vec3;
    /// use phongkit_conform::bench::scenes;
    /// use phongkit_conform::gpu::{Gpu, SceneKernel};
    /// use phongkit::specialise::{SceneFeatures, ScenePlan};
    ///
    /// let gpu = Gpu::lavapipe().unwrap(); // or Gpu::from_device(&device, &queue)
    /// let scene = scenes::named("4 point").unwrap();
    /// let features = SceneFeatures::of_lights(&scene.lights, true);
    /// let fragments = scenes::fragments(256, 8.0, scene.material);
    /// let run = SceneKernel::new(&gpu, &features)
    ///     .unwrap()
    ///     .run(&scene.lights, &scene.material, &fragments, 1)
    ///     .unwrap();
    /// let plan = ScenePlan::new(&scene.lights, features, &scene.material).unwrap();
    /// for (f, c) in fragments.iter().zip(&run.colors) {
    ///     let gpu = Vec3::new(c[0], c[1], c[2]);
    ///     assert!((gpu - plan.shade(f)).abs().max_element() < 1e-4);
    /// }
    /// ```
    pub fn new(gpu: &Gpu, features: &SceneFeatures) -> Result<SceneKernel, GpuError> {
        let wgsl = compute_wgsl(features)?;
        SceneKernel::build(
            gpu,
            features,
            features,
            wgsl,
            Stage::Compute.entry_point(),
            &[],
        )
    }

    /// Builds the compute scene shader for `features` with the light counts of `counts`
    /// fixed when its pipeline is created (its `override` constants): one shader text for
    /// any lights, looping to constants as a specialised shader does. Its
    /// [`SceneKernel::run`] takes only lights of exactly those counts.
    ///
    /// ```
    /// use phongkit_conform::bench::scenes;
    /// use phongkit_conform::gpu::{Gpu, SceneKernel};
    /// use phongkit::specialise::{PipelineCounts, SceneFeatures};
    ///
    /// let gpu = Gpu::lavapipe().unwrap();
    /// let four_points = scenes::named("4 point").unwrap();
    /// let one_sun = scenes::named("1 directional").unwrap();
    /// let counts = PipelineCounts::of_lights(&SceneFeatures::GENERIC, &four_points.lights).unwrap();
    /// let kernel = SceneKernel::with_counts(&gpu, &SceneFeatures::GENERIC, &counts).unwrap();
    /// let fragments = scenes::fragments(256, 8.0, four_points.material);
    /// let fixed = kernel.run(&four_points.lights, &four_points.material, &fragments, 1).unwrap();
    /// let runtime = SceneKernel::new(&gpu, &SceneFeatures::GENERIC).unwrap();
    /// let generic = runtime.run(&four_points.lights, &four_points.material, &fragments, 1).unwrap();
    /// assert_eq!(fixed.colors, generic.colors);
    /// // Other counts need another pipeline.
    /// assert!(kernel.run(&one_sun.lights, &one_sun.material, &fragments, 1).is_err());
    /// ```
    pub fn with_counts(
        gpu: &Gpu,
        features: &SceneFeatures,
        counts: &PipelineCounts,
    ) -> Result<SceneKernel, GpuError> {
        let wgsl = compute_wgsl(features)?;
        SceneKernel::build(
            gpu,
            features,
            &counts.admits,
            wgsl,
            Stage::Compute.entry_point(),
            &counts.constants,
        )
    }

    /// A kernel of any WGSL compute shader that reads the compute scene shader's bindings
    /// (the documented layout of [`phongkit::specialise::scene_wgsl`]) with the array sizes
    /// of `layout`, or some of them, from entry point `entry_point`: a hand-written kernel
    /// run on exactly the buffers phongkit's own shaders get (`phongkit bench
    /// specialisation`'s baseline). Only the bindings `wgsl` declares are bound.
    pub fn from_wgsl(
        gpu: &Gpu,
        layout: &SceneFeatures,
        wgsl: String,
        entry_point: &str,
    ) -> Result<SceneKernel, GpuError> {
        SceneKernel::build(gpu, layout, layout, wgsl, entry_point, &[])
    }

    /// The kernel of `wgsl`'s `entry_point` on the bindings of `layout`, its pipeline
    /// created with the override values `constants`, taking the lights `admits` takes.
    fn build(
        gpu: &Gpu,
        layout: &SceneFeatures,
        admits: &SceneFeatures,
        wgsl: String,
        entry_point: &str,
        constants: &[(&str, f64)],
    ) -> Result<SceneKernel, GpuError> {
        let parsed = naga::front::wgsl::parse_str(&wgsl)
            .map_err(|e| shader_error(e.emit_to_string(&wgsl)))?;
        let bindings = parsed
            .global_variables
            .iter()
            .filter_map(|(_, g)| g.binding.as_ref())
            .filter(|b| b.group == 0)
            .map(|b| b.binding)
            .collect();
        let scope = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = gpu
            .device
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("scene"),
                source: wgpu::ShaderSource::Wgsl(Cow::Owned(wgsl)),
            });
        let pipeline = gpu
            .device
            .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("scene"),
                layout: None,
                module: &module,
                entry_point: Some(entry_point),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants,
                    ..Default::default()
                },
                cache: None,
            });
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(shader_error(e.to_string()));
        }
        Ok(SceneKernel {
            gpu: gpu.clone(),
            features: *layout,
            admits: *admits,
            bindings,
            pipeline,
        })
    }

    /// Shades `fragments` (all with `material_value`) lit by `lights`, `repetitions` times
    /// (at least once), timing each dispatch when the device has timestamp queries.
    pub fn run(
        &self,
        lights: &Lights,
        material_value: &Material,
        fragments: &[Fragment],
        repetitions: usize,
    ) -> Result<TimedColors, GpuError> {
        self.admits.admits(lights)?;
        let gpu = &self.gpu;
        let max =
            gpu.limits.max_compute_workgroups_per_dimension as usize * WORKGROUP_SIZE as usize;
        if fragments.is_empty() || fragments.len() > max {
            return Err(GpuError::Limit(format!(
                "{} fragments in one dispatch, the device takes 1 to {max}",
                fragments.len()
            )));
        }
        let device = &gpu.device;
        let init = |label, contents: &[u8], usage| gpu.buffer_with(label, contents, usage);
        let material = material_binding(material_value);
        let material = init(material.block, &material.bytes, wgpu::BufferUsages::UNIFORM);
        let f = &self.features;
        let lights_buffers = scene_buffers(gpu, f, Stage::Compute, lights);
        let gpu_fragments: Vec<GpuFragment> = fragments.iter().map(GpuFragment::from).collect();
        let fragment_buffer = init(
            "fragments",
            bytemuck::cast_slice(&gpu_fragments),
            wgpu::BufferUsages::STORAGE,
        );
        let color_bytes = (fragments.len() * 16) as u64;
        let colors = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("colors"),
            size: color_bytes,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let mut entries: Vec<(u32, &wgpu::Buffer)> = lights_buffers
            .iter()
            .map(|(b, buffer)| (*b, buffer))
            .collect();
        entries.push((1, &material));
        // Range culling's bindings, only when the shader culls.
        let ranges: Vec<(u32, wgpu::Buffer)> = range_bindings(f, lights, material_value)
            .into_iter()
            .map(|b| {
                (
                    b.binding,
                    init(b.block, &b.bytes, wgpu::BufferUsages::STORAGE),
                )
            })
            .collect();
        entries.extend(ranges.iter().map(|(binding, buffer)| (*binding, buffer)));
        entries.push((5, &fragment_buffer));
        entries.push((6, &colors));
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene"),
            layout: &self.pipeline.get_bind_group_layout(0),
            entries: &entries
                .iter()
                .filter(|(binding, _)| self.bindings.contains(binding))
                .map(|(binding, b)| wgpu::BindGroupEntry {
                    binding: *binding,
                    resource: b.as_entire_binding(),
                })
                .collect::<Vec<_>>(),
        });
        let workgroups = (fragments.len() as u32).div_ceil(WORKGROUP_SIZE);
        let mut times = Vec::new();
        for _ in 0..repetitions.max(1) {
            let time =
                super::timed_dispatch(gpu, "scene", &self.pipeline, &bind_group, workgroups)?;
            times.extend(time);
        }
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("colors read-back"),
            size: color_bytes,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(&colors, 0, &readback, 0, color_bytes);
        gpu.queue.submit([encoder.finish()]);
        let colors = super::read_buffer(&gpu.device, &readback, color_bytes)?;
        gpu.take_uncaptured()?;
        Ok(TimedColors { colors, times })
    }
}
