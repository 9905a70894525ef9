//! The device every GPU entry point runs on: the caller's own ([`Gpu::from_device`]), or
//! one opened here (lavapipe, chosen deterministically, or any adapter: [`Gpu::open`]).

use std::sync::{Arc, Mutex};

use super::GpuError;

/// A Vulkan driver on the CPU, chosen by its adapter's name (never "the first CPU
/// adapter": with Chromium installed the loader may list SwiftShader before lavapipe).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Driver {
    /// Mesa's lavapipe (llvmpipe's gallivm JIT), package `mesa-vulkan-drivers`.
    Lavapipe,
    /// Google's SwiftShader (the Subzero JIT), as Debian's `chromium` ships it:
    /// `/usr/lib/chromium/vk_swiftshader_icd.json`, which the Vulkan loader sees once
    /// `VK_ADD_DRIVER_FILES` names it (the `phongkit` command sets it for
    /// `--driver swiftshader`).
    SwiftShader,
}

impl Driver {
    /// Where Debian's `chromium` puts SwiftShader's Vulkan ICD file.
    pub const SWIFTSHADER_ICD: &str = "/usr/lib/chromium/vk_swiftshader_icd.json";

    /// Its command-line name: `lavapipe` or `swiftshader`.
    pub fn name(self) -> &'static str {
        match self {
            Driver::Lavapipe => "lavapipe",
            Driver::SwiftShader => "swiftshader",
        }
    }

    /// Whether `info` is this driver's adapter.
    pub fn is(self, info: &wgpu::AdapterInfo) -> bool {
        info.device_type == wgpu::DeviceType::Cpu
            && match self {
                Driver::Lavapipe => info.name.starts_with("llvmpipe"),
                Driver::SwiftShader => info.name.starts_with("SwiftShader"),
            }
    }

    /// How to install it.
    fn install(self) -> &'static str {
        match self {
            Driver::Lavapipe => INSTALL,
            Driver::SwiftShader => {
                "install SwiftShader with `apt-get install chromium` (it ships \
                 /usr/lib/chromium/vk_swiftshader_icd.json) and name that file in \
                 VK_ADD_DRIVER_FILES (`phongkit --driver swiftshader` does)"
            }
        }
    }
}

/// Which adapter [`Gpu::open`] opens.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Adapter {
    /// wgpu's high-performance adapter on any backend: the machine's GPU where it has one.
    Any,
    /// Mesa's lavapipe (a Vulkan CPU adapter, chosen deterministically), as phongkit's
    /// conformance runs use.
    Lavapipe,
}

/// A wgpu device and its queue, as every GPU entry point of this crate takes them: the
/// caller's own ([`Gpu::from_device`]), or one opened here ([`Gpu::open`]). Cloning it
/// clones handles to the same device.
#[derive(Clone)]
pub struct Gpu {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// What the adapter says about itself.
    pub info: wgpu::AdapterInfo,
    /// The limits the device was created with (the adapter's own).
    pub limits: wgpu::Limits,
    /// Errors that escaped an error scope (wgpu would panic on them otherwise), on a
    /// device opened here; `None` on a caller's device, whose handler stays the caller's.
    uncaptured: Option<Arc<Mutex<Vec<String>>>>,
}

const INSTALL: &str = "install Mesa's lavapipe with `apt-get install mesa-vulkan-drivers` \
                       (or run `bash scripts/setup-system.sh`)";

impl Gpu {
    /// The caller's device and queue (handles to them: wgpu's are reference-counted).
    /// Everything this crate dispatches goes to `queue`; the device's uncaptured-error
    /// handler stays the caller's. The SPIR-V conformance backend needs
    /// `Features::PASSTHROUGH_SHADERS` (the runner says so when it is missing).
    ///
    /// ```
    /// use glam::{Vec3, vec3};
    /// use phongkit::scene::{Fragment, Lights, Material, PointLight};
    /// use phongkit::specialise::SceneFeatures;
    /// use phongkit_conform::gpu::{Gpu, SceneKernel};
    ///
    /// // The renderer's own instance, adapter, device and queue...
    /// let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    /// desc.backends = wgpu::Backends::VULKAN;
    /// let instance = wgpu::Instance::new(desc);
    /// let adapter = pollster::block_on(instance.request_adapter(&Default::default())).unwrap();
    /// let (device, queue) = pollster::block_on(adapter.request_device(&Default::default())).unwrap();
    /// // ...run a scene kernel.
    /// let gpu = Gpu::from_device(&device, &queue);
    /// let lights = Lights {
    ///     camera: vec3(0.0, 0.0, 5.0),
    ///     point: vec![PointLight { position: vec3(1.0, 2.0, 3.0), color: Vec3::ONE, specular: Vec3::ONE, attenuation: Vec3::X }],
    ///     ..Lights::default()
    /// };
    /// let material = Material::diffuse(vec3(0.2, 0.5, 0.9));
    /// let fragments = [Fragment { position: Vec3::ZERO, normal: Vec3::Z, material }];
    /// let features = SceneFeatures::of_lights(&lights, false);
    /// let kernel = SceneKernel::new(&gpu, &features).unwrap();
    /// let colors = kernel.run(&lights, &material, &fragments, 1).unwrap().colors;
    /// let want = phongkit::reference::f32::shade(&lights, &fragments[0]);
    /// assert!((Vec3::from_slice(&colors[0][..3]) - want).abs().max_element() < 1e-5);
    /// ```
    pub fn from_device(device: &wgpu::Device, queue: &wgpu::Queue) -> Gpu {
        Gpu {
            device: device.clone(),
            queue: queue.clone(),
            info: device.adapter_info(),
            limits: device.limits(),
            uncaptured: None,
        }
    }

    /// Mesa's lavapipe, with the features phongkit's conformance runs use: the device the
    /// `phongkit` command opens by default ([`Gpu::cpu`] of [`Driver::Lavapipe`]).
    ///
    /// ```no_run
    /// let gpu = phongkit_conform::gpu::Gpu::lavapipe().unwrap();
    /// println!("{}", gpu.describe());
    /// ```
    pub fn lavapipe() -> Result<Gpu, GpuError> {
        Gpu::cpu(Driver::Lavapipe)
    }

    /// The Vulkan adapter of `driver` (by its name), with the features phongkit's
    /// conformance runs use. A missing driver is [`GpuError::NoAdapter`] naming the
    /// package that ships it.
    pub fn cpu(driver: Driver) -> Result<Gpu, GpuError> {
        pollster::block_on(Gpu::new_cpu(driver))
    }

    /// A device of its own on the adapter `choice` names. [`Adapter::Any`] takes whatever
    /// GPU the machine has; [`Adapter::Lavapipe`] is [`Gpu::lavapipe`].
    ///
    /// ```no_run
    /// use phongkit_conform::gpu::{Adapter, Gpu};
    /// let gpu = Gpu::open(Adapter::Any).unwrap();
    /// println!("{}", gpu.describe());
    /// ```
    pub fn open(choice: Adapter) -> Result<Gpu, GpuError> {
        match choice {
            Adapter::Lavapipe => Gpu::lavapipe(),
            Adapter::Any => pollster::block_on(Gpu::any()),
        }
    }

    /// wgpu's high-performance adapter, with the optional features it has: on the
    /// primary backends (Vulkan, Metal, DX12) first, then on any (OpenGL too).
    async fn any() -> Result<Gpu, GpuError> {
        let mut last_error = String::new();
        let mut found = None;
        for backends in [wgpu::Backends::PRIMARY, wgpu::Backends::all()] {
            let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
            desc.backends = backends;
            desc.flags = wgpu::InstanceFlags::empty();
            let instance = wgpu::Instance::new(desc);
            match instance
                .request_adapter(&wgpu::RequestAdapterOptions {
                    power_preference: wgpu::PowerPreference::HighPerformance,
                    ..Default::default()
                })
                .await
            {
                Ok(a) => {
                    found = Some(a);
                    break;
                }
                Err(e) => last_error = e.to_string(),
            }
        }
        let adapter = found.ok_or_else(|| {
            GpuError::NoAdapter(format!("no adapter on any backend ({last_error})"))
        })?;
        let optional = wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::SHADER_F16;
        let features = adapter.features() & optional;
        Gpu::from_adapter(adapter, features).await
    }

    async fn new_cpu(driver: Driver) -> Result<Gpu, GpuError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = wgpu::Backends::VULKAN;
        // Debug builds would otherwise ask for validation layers.
        desc.flags = wgpu::InstanceFlags::empty();
        let instance = wgpu::Instance::new(desc);
        let mut adapters: Vec<wgpu::Adapter> = instance
            .enumerate_adapters(wgpu::Backends::VULKAN)
            .await
            .into_iter()
            .filter(|a| driver.is(&a.get_info()))
            .collect();
        // Deterministic: the same adapter every run, whatever order the loader lists them.
        adapters.sort_by_key(|a| {
            let i = a.get_info();
            (i.name, i.driver_info)
        });
        let adapter = match adapters.into_iter().next() {
            Some(a) => a,
            // No Vulkan device at all: the loader itself may be missing or broken.
            None if instance
                .enumerate_adapters(wgpu::Backends::VULKAN)
                .await
                .is_empty() =>
            {
                return Err(GpuError::NoAdapter(format!(
                    "no Vulkan device found (a missing or broken Vulkan loader, or no driver); \
                     install the loader with `apt-get install libvulkan1` and {}",
                    driver.install()
                )));
            }
            None => {
                return Err(GpuError::NoAdapter(format!(
                    "no {} Vulkan adapter found; {}",
                    driver.name(),
                    driver.install()
                )));
            }
        };
        let needed = wgpu::Features::PASSTHROUGH_SHADERS;
        if !adapter.features().contains(needed) {
            return Err(GpuError::Device(format!(
                "{} lacks PASSTHROUGH_SHADERS",
                adapter.get_info().name
            )));
        }
        // Optional: timestamps for the benchmarks, f16 shaders for the `f16` variant.
        let optional = wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::SHADER_F16;
        let features = needed | (adapter.features() & optional);
        Gpu::from_adapter(adapter, features).await
    }

    /// The device of `adapter` with `features` (which it has) and its own limits.
    async fn from_adapter(
        adapter: wgpu::Adapter,
        features: wgpu::Features,
    ) -> Result<Gpu, GpuError> {
        let info = adapter.get_info();
        let limits = adapter.limits();
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("phongkit"),
                required_features: features,
                required_limits: limits.clone(),
                ..Default::default()
            })
            .await
            .map_err(|e| GpuError::Device(format!("{}: {e}", info.name)))?;
        let uncaptured = Arc::new(Mutex::new(Vec::new()));
        let sink = uncaptured.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut v) = sink.lock() {
                v.push(e.to_string());
            }
        }));
        Ok(Gpu {
            device,
            queue,
            info,
            limits,
            uncaptured: Some(uncaptured),
        })
    }

    /// One line naming the adapter and driver (and the driver's version where it gives
    /// one), e.g. for reports.
    pub fn describe(&self) -> String {
        match self.info.driver_info.as_str() {
            "" => format!("{} ({})", self.info.name, self.info.driver),
            version => format!("{} ({}, {version})", self.info.name, self.info.driver),
        }
    }

    /// A buffer holding `contents` (padded to 4 bytes), written through the queue.
    /// Unlike `wgpu::util::DeviceExt::create_buffer_init`, which panics when the device is
    /// lost, a lost device here surfaces as an error at the next poll or error scope.
    pub fn buffer_with(
        &self,
        label: &str,
        contents: &[u8],
        usage: wgpu::BufferUsages,
    ) -> wgpu::Buffer {
        let size = (contents.len() as u64)
            .next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT)
            .max(wgpu::COPY_BUFFER_ALIGNMENT);
        let buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut padded = contents.to_vec();
        padded.resize(size as usize, 0);
        self.queue.write_buffer(&buffer, 0, &padded);
        buffer
    }

    /// Fails with the first error wgpu reported outside an error scope, if any.
    pub(crate) fn take_uncaptured(&self) -> Result<(), GpuError> {
        let Some(uncaptured) = &self.uncaptured else {
            return Ok(());
        };
        let mut v = uncaptured
            .lock()
            .map_err(|_| GpuError::Run("error log poisoned".into()))?;
        match v.drain(..).next() {
            Some(e) => Err(GpuError::Run(e)),
            None => Ok(()),
        }
    }
}
