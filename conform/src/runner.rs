//! A conformance batch on a set of backends: uploaded once to the wgpu buffers
//! ([`crate::gpu`]) when a wgpu backend runs, and handed as it is to the raw-OpenGL
//! runners ([`crate::gl`]) and to the browser page ([`crate::browser`]). This is the one
//! module that knows them all.

use std::time::{Duration, Instant};

use crate::backend::Backend;
use crate::browser::{Browser, BrowserError, Kernel};
use crate::gl::GlError;
use crate::gl::compute::ComputeRunner;
use crate::gl::fragment::{FragmentRunner, Version};
use crate::gpu::dispatch::Dispatcher;
use crate::gpu::{Gpu, GpuError};
use phongkit::layout::{Batch, GpuResult};

/// A failed conformance dispatch, from the layer that failed.
#[derive(Clone, Debug, thiserror::Error)]
pub enum RunError {
    /// A wgpu backend (or the device) failed.
    #[error(transparent)]
    Gpu(#[from] GpuError),
    /// A raw-OpenGL backend failed.
    #[error("the {backend} backend: {source}")]
    Gl {
        /// Which backend.
        backend: &'static str,
        /// What OpenGL said.
        source: GlError,
    },
    /// The browser backend failed (Chromium, its page or Tint).
    #[error("the browser backend: {0}")]
    Browser(#[from] BrowserError),
    /// A backend that runs the committed GLSL includes was asked for another library.
    #[error("the {0} backend runs the committed glsl/ includes, not another library")]
    CommittedOnly(&'static str),
}

impl RunError {
    /// The error of the raw-OpenGL backend `backend`, OpenGL's error kept as its source.
    fn gl(backend: Backend) -> impl Fn(GlError) -> RunError {
        move |source| RunError::Gl {
            backend: backend.name(),
            source,
        }
    }
}

/// The conformance kernel on a set of backends, with its buffers.
pub struct Runner {
    wgpu: Dispatcher,
    pipelines: Vec<(Backend, Pipeline)>,
}

/// How one backend runs: a wgpu compute pipeline, or raw OpenGL.
enum Pipeline {
    Wgpu(wgpu::ComputePipeline),
    Gl(Box<ComputeRunner>),
    GlFragment(Box<FragmentRunner>),
    Browser(Box<(Browser, Kernel)>),
}

impl Pipeline {
    /// The OpenGL context's or the browser's description and case limit, for the
    /// backends that do not run on the run's wgpu device.
    fn gl(&self) -> Option<(String, usize)> {
        match self {
            Pipeline::Wgpu(_) => None,
            Pipeline::Gl(r) => Some((r.describe(), r.max_cases())),
            Pipeline::GlFragment(r) => Some((r.describe(), r.max_cases())),
            Pipeline::Browser(b) => Some((b.0.describe(), b.0.max_cases())),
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
    /// OpenGL context, the browser backend its own headless Chromium).
    ///
    /// ```
    /// use phongkit::layout::Batch;
    /// use phongkit_conform::backend::Backend;
    /// use phongkit_conform::conformance::cases::{Case, random_case};
    /// use phongkit_conform::gpu::Gpu;
    /// use phongkit_conform::runner::Runner;
    /// use phongkit::reference::interval;
    ///
    /// let cases: Vec<_> = (0..64).map(|i| random_case(7, i)).collect();
    /// let gpu = Gpu::lavapipe().unwrap(); // or your own: Gpu::from_device(&device, &queue)
    /// let mut runner = Runner::new(&gpu, &[Backend::Wgsl, Backend::Spirv]).unwrap();
    /// for backend in runner.run(&Batch::from_cases(cases.iter().map(Case::inputs))).unwrap() {
    ///     for (case, r) in cases.iter().zip(&backend.results) {
    ///         let bounds = interval::shade_unclamped(&case.lights, &case.fragment).to_array();
    ///         for ch in 0..3 {
    ///             assert!(bounds[ch].contains(f64::from(r.unclamped[ch])), "{:?}", backend.backend);
    ///         }
    ///     }
    /// }
    /// ```
    pub fn new(gpu: &Gpu, backends: &[Backend]) -> Result<Runner, RunError> {
        Runner::build(gpu, backends, None)
    }

    /// Builds the kernel around another WGSL library with the same public functions (a
    /// variant, or a deliberately broken copy in a mutation test). Only the `wgsl`,
    /// `spirv` and `browser` backends, which start from WGSL, take it; the others run the
    /// committed GLSL includes and are refused ([`RunError::CommittedOnly`]).
    pub fn with_library(
        gpu: &Gpu,
        backends: &[Backend],
        library: &str,
    ) -> Result<Runner, RunError> {
        Runner::build(gpu, backends, Some(library))
    }

    /// The runner of `backends` on `library`, or on phongkit's own library and committed
    /// includes (`None`).
    fn build(gpu: &Gpu, backends: &[Backend], library: Option<&str>) -> Result<Runner, RunError> {
        let wgpu = Dispatcher::new(gpu);
        let pipelines = backends
            .iter()
            .map(|&b| {
                if library.is_some() && !b.is_from_wgsl() {
                    return Err(RunError::CommittedOnly(b.name()));
                }
                let library = library.unwrap_or(phongkit::WGSL);
                let gl = RunError::gl(b);
                let p = match b {
                    Backend::Gl => Pipeline::Gl(Box::new(ComputeRunner::new().map_err(gl)?)),
                    Backend::Gl330 => Pipeline::GlFragment(Box::new(
                        FragmentRunner::new(Version::Core330).map_err(gl)?,
                    )),
                    Backend::Gl300es => Pipeline::GlFragment(Box::new(
                        FragmentRunner::new(Version::Es300).map_err(gl)?,
                    )),
                    Backend::Browser => {
                        let mut browser = Browser::start()?;
                        let kernel = browser.kernel(library)?;
                        Pipeline::Browser(Box::new((browser, kernel)))
                    }
                    Backend::Wgsl | Backend::Spirv | Backend::Glsl => {
                        Pipeline::Wgpu(wgpu.pipeline(b, library)?)
                    }
                };
                Ok((b, p))
            })
            .collect::<Result<_, RunError>>()?;
        Ok(Runner { wgpu, pipelines })
    }

    /// The adapter and driver this runner uses.
    pub fn describe(&self) -> String {
        let mut d = self.wgpu.gpu().describe();
        for (b, p) in &self.pipelines {
            if let Some((gl, _)) = p.gl() {
                d.push_str(&format!("; {}: {gl}", b.name()));
            }
        }
        d
    }

    /// The largest number of cases one batch may hold on this device (and on the OpenGL
    /// contexts of the gl backends).
    pub fn max_cases(&self) -> usize {
        self.pipelines
            .iter()
            .filter_map(|(_, p)| p.gl().map(|(_, max)| max))
            .fold(self.wgpu.max_cases(), usize::min)
    }

    /// Runs `batch` on every backend of this runner, in order.
    pub fn run(&mut self, batch: &Batch) -> Result<Vec<BackendResults>, RunError> {
        self.wgpu.check_limits(batch)?;
        if batch.cases.is_empty() {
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
        // The wgpu buffers, uploaded once, by the first wgpu pipeline to need them.
        let Runner { wgpu, pipelines } = self;
        let mut uploaded = None;
        let mut out = Vec::with_capacity(pipelines.len());
        for (backend, pipeline) in pipelines.iter_mut() {
            let start = Instant::now();
            let gl = RunError::gl(*backend);
            let results = match pipeline {
                Pipeline::Wgpu(p) => {
                    let u = uploaded.get_or_insert_with(|| wgpu.upload(batch));
                    wgpu.dispatch(p, u)?
                }
                Pipeline::Gl(r) => r.run(batch).map_err(gl)?,
                Pipeline::GlFragment(r) => r.run(batch).map_err(gl)?,
                Pipeline::Browser(b) => {
                    let (browser, kernel) = &mut **b;
                    browser.run(kernel, batch)?
                }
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
