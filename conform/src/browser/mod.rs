//! The `browser` backend: WGSL through **Tint** (Dawn) in headless Chromium, on the
//! browser's WebGPU (SwiftShader there). phongkit serves a page on 127.0.0.1
//! ([`server`](self)), starts Chromium on it with a throw-away profile, and hands the page
//! jobs: compile a WGSL module and report Tint's messages ([`Browser::compile`]), or run
//! the conformance kernel on a batch and post the results back ([`Browser::run`]).
//!
//! Every wait has a time limit, a Chromium that is missing, exits or hangs is one error
//! ([`BrowserError`]), and dropping the [`Browser`] kills Chromium's process group, waits
//! for it and removes its profile directory (also on Ctrl-C, which the waits poll).
//!
//! ```no_run
//! use phongkit::layout::Batch;
//! use phongkit_conform::browser::Browser;
//! use phongkit_conform::conformance::cases::{Case, random_case};
//!
//! let cases: Vec<_> = (0..64).map(|i| random_case(7, i)).collect();
//! let mut browser = Browser::start()?;
//! let kernel = browser.kernel(phongkit::WGSL)?; // Tint's messages: kernel.messages
//! let results = browser.run(&kernel, &Batch::from_cases(cases.iter().map(Case::inputs)))?;
//! assert_eq!(results.len(), 64);
//! # Ok::<(), phongkit_conform::browser::BrowserError>(())
//! ```

mod chromium;
mod interrupt;
mod server;

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use phongkit::layout::{Batch, GpuCase, GpuResult};
use serde::Deserialize;

pub use chromium::CHROMIUM_ENV;
use chromium::Chromium;
pub use server::WEBGPU_JS;
use server::{Job, Reply, Server};

/// The environment variable that sets the base time limit, in seconds, of the browser's
/// start and of each job (default 60; a batch gets 20 us more per case).
pub const TIMEOUT_ENV: &str = "PHONGKIT_BROWSER_TIMEOUT";

/// Why the browser backend could not run.
#[derive(Clone, Debug, thiserror::Error)]
pub enum BrowserError {
    /// There is no Chromium to run.
    #[error(
        "Chromium (`{0}`) is not installed: install it with `apt-get install chromium` \
         (or name another in {CHROMIUM_ENV})"
    )]
    Missing(String),
    /// Chromium, its profile directory or the local server could not be set up.
    #[error("the browser could not start: {0}")]
    Start(String),
    /// Chromium exited (crashed) while phongkit waited for it.
    #[error("{why} before it could {doing}; its last output: {log}")]
    Exited {
        /// How it exited.
        why: String,
        /// What phongkit was waiting for.
        doing: String,
        /// The last lines Chromium wrote.
        log: String,
    },
    /// Chromium did not answer within the time limit.
    #[error("Chromium did not {doing} within {seconds} s (set {TIMEOUT_ENV} to wait longer)")]
    Timeout {
        /// What phongkit was waiting for.
        doing: String,
        /// The limit.
        seconds: u64,
    },
    /// The page has no WebGPU adapter or device.
    #[error("the browser has no WebGPU: {0}")]
    NoWebGpu(String),
    /// Tint refused a module (or its pipeline).
    #[error("Tint refused {name}: {}", .errors.join("; "))]
    Compile {
        /// The module.
        name: String,
        /// Tint's errors.
        errors: Vec<String>,
    },
    /// The page reported a failure (a WebGPU error, a lost device).
    #[error("the browser page failed: {0}")]
    Page(String),
    /// The page's answer was not what was asked for.
    #[error("the browser page answered {0}")]
    Protocol(String),
    /// SIGINT or SIGTERM arrived; Chromium was stopped.
    #[error("interrupted; Chromium was stopped")]
    Interrupted,
}

/// The limits of the page's WebGPU device (the adapter's own).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct Limits {
    /// `maxStorageBufferBindingSize`.
    pub max_storage_buffer_binding_size: u64,
    /// `maxComputeWorkgroupsPerDimension`.
    pub max_compute_workgroups_per_dimension: u64,
}

/// What the page says about its WebGPU adapter.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct PageInfo {
    /// `GPUAdapterInfo`: vendor, architecture, device and description, as given.
    pub adapter: BTreeMap<String, String>,
    /// The adapter's features (`shader-f16`, `timestamp-query`, ...).
    pub features: Vec<String>,
    /// The device's limits.
    pub limits: Limits,
    /// `navigator.userAgent`.
    pub user_agent: String,
    /// The browser's full version, from `navigator.userAgentData` ("Chromium 156.0.8078.149").
    #[serde(default)]
    pub browser_version: String,
}

/// The page's hello: its adapter, or why it has none.
#[derive(Deserialize)]
struct Hello {
    error: Option<String>,
    #[serde(flatten)]
    info: Option<PageInfo>,
}

/// One of Tint's compilation messages (`GPUCompilationMessage`).
#[derive(Clone, Debug, PartialEq, Eq, Deserialize)]
pub struct Message {
    /// `error`, `warning` or `info`.
    #[serde(rename = "type")]
    pub kind: String,
    /// The line (1-based; 0 when Tint gives none).
    pub line: u64,
    /// The column (1-based; 0 when Tint gives none).
    pub column: u64,
    /// The text.
    pub message: String,
}

impl std::fmt::Display for Message {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}:{}: {}: {}",
            self.line, self.column, self.kind, self.message
        )
    }
}

/// A WGSL module to compile on Tint, with the pipelines to build from it (Tint's back
/// end runs per pipeline, so a module alone is checked by its front end only).
#[derive(Clone, Debug)]
pub struct Module {
    /// Its name in messages.
    pub name: String,
    /// The WGSL.
    pub code: String,
    /// The pipelines to create.
    pub pipelines: Vec<Pipeline>,
}

/// A pipeline of a [`Module`] (`layout: 'auto'`).
#[derive(Clone, Debug, serde::Serialize)]
#[serde(tag = "kind", rename_all = "camelCase")]
pub enum Pipeline {
    /// A compute pipeline on `entry`, with pipeline-overridable `constants`.
    Compute {
        /// The entry point.
        entry: String,
        /// `GPUProgrammableStage.constants`.
        constants: BTreeMap<String, f64>,
    },
    /// A render pipeline: the module's `fragment` entry point (with `constants`, to an
    /// `rgba16float` target) fed by `vertex` in `vertex_code` (`None`: this module). With
    /// `vertex_inputs`, the vertex stage reads phongkit's vertex layout: position and
    /// normal, `float32x3` at locations 0 and 1.
    #[serde(rename_all = "camelCase")]
    Render {
        /// The vertex stage's module, if not this one.
        vertex_code: Option<String>,
        /// The vertex entry point.
        vertex: String,
        /// Whether the vertex stage reads position and normal.
        vertex_inputs: bool,
        /// The fragment entry point.
        fragment: String,
        /// The fragment stage's pipeline-overridable constants.
        constants: BTreeMap<String, f64>,
    },
}

impl Pipeline {
    /// A compute pipeline on `entry` with the overrides at their defaults.
    pub fn compute(entry: &str) -> Pipeline {
        Pipeline::Compute {
            entry: entry.to_string(),
            constants: BTreeMap::new(),
        }
    }
}

/// What Tint said about a [`Module`].
#[derive(Clone, Debug, Deserialize)]
pub struct Compiled {
    /// `getCompilationInfo()`'s messages.
    pub messages: Vec<Message>,
    /// Pipeline creation and validation errors.
    pub errors: Vec<String>,
}

impl Compiled {
    /// Every error: the error messages and the pipeline errors.
    pub fn all_errors(&self) -> Vec<String> {
        self.messages
            .iter()
            .filter(|m| m.kind == "error")
            .map(Message::to_string)
            .chain(self.errors.iter().cloned())
            .collect()
    }
}

/// The conformance kernel, compiled on the page.
#[derive(Clone, Debug)]
pub struct Kernel {
    id: u64,
    /// Tint's messages about it (warnings and infos; an error fails [`Browser::kernel`]).
    pub messages: Vec<Message>,
}

/// Headless Chromium on phongkit's page, ready for jobs.
pub struct Browser {
    // Field order is drop order: Chromium goes before the server and the signal guard.
    chromium: Chromium,
    server: Server,
    _guard: interrupt::Guard,
    info: PageInfo,
    next_job: u64,
    timeout: Duration,
    /// How each earlier launch exited before its page loaded ([`Browser::launch_until`]).
    crashes_at_start: Vec<String>,
}

/// How many times [`Browser::start`] and [`Browser::open_site`] launch Chromium, each with a
/// fresh profile, when it exits before its page has loaded (a crash at start, which a
/// loaded machine sees now and then: a SIGSEGV within a second of the launch, before the
/// page ran).
const START_TRIES: usize = 3;

/// The base time limit ([`TIMEOUT_ENV`], default 60 s).
fn base_timeout() -> Duration {
    let seconds = std::env::var(TIMEOUT_ENV)
        .ok()
        .and_then(|s| s.parse::<u64>().ok())
        .filter(|&s| s > 0)
        .unwrap_or(60);
    Duration::from_secs(seconds)
}

impl Browser {
    /// The server (phongkit's page, or the files under `root`) and Chromium on `page`.
    fn launch(root: Option<&std::path::Path>, page: &str) -> Result<Browser, BrowserError> {
        let guard = interrupt::Guard::new();
        let server = Server::start(root.map(std::path::Path::to_path_buf))
            .map_err(|e| BrowserError::Start(format!("a server on 127.0.0.1: {e}")))?;
        let chromium =
            Chromium::start(&format!("{}{}", server.url(), page.trim_start_matches('/')))?;
        Ok(Browser {
            chromium,
            server,
            _guard: guard,
            info: PageInfo::default(),
            next_job: 0,
            timeout: base_timeout(),
            crashes_at_start: Vec::new(),
        })
    }

    /// Launches the server and Chromium on `page` and waits for `ready`, doing `doing`. A
    /// Chromium that exits before then is launched again with a fresh profile, up to
    /// [`START_TRIES`] launches in all; the browser keeps how the earlier ones exited.
    fn launch_until<T>(
        root: Option<&std::path::Path>,
        page: &str,
        doing: &str,
        mut ready: impl FnMut(&mut server::State) -> Option<T>,
    ) -> Result<(Browser, T), BrowserError> {
        let mut crashes = Vec::new();
        loop {
            let mut browser = Browser::launch(root, page)?;
            match browser.wait(doing, browser.timeout, &mut ready) {
                Ok(t) => {
                    browser.crashes_at_start = crashes;
                    return Ok((browser, t));
                }
                Err(BrowserError::Exited { why, doing, log }) => {
                    crashes.push(why);
                    if crashes.len() == START_TRIES {
                        return Err(BrowserError::Exited {
                            why: crashes.join(", then "),
                            doing,
                            log,
                        });
                    }
                }
                Err(e) => return Err(e),
            }
        }
    }

    /// Starts Chromium ([`CHROMIUM_ENV`], default `chromium`) on the page and waits for
    /// its WebGPU adapter. A Chromium that exits before the page says hello is launched
    /// again with a fresh profile, up to three launches in all; the browser then says so in
    /// [`Browser::describe`] and [`Browser::crashes_at_start`]. Nothing but the launch is
    /// repeated: once the page has said hello, an exit is an error.
    pub fn start() -> Result<Browser, BrowserError> {
        let (mut browser, hello) = Browser::launch_until(None, "", "load the page", Server::hello)?;
        let hello: Hello = serde_json::from_str(&hello)
            .map_err(|e| BrowserError::Protocol(format!("a hello that does not parse: {e}")))?;
        match (hello.error, hello.info) {
            (Some(error), _) => return Err(BrowserError::NoWebGpu(error)),
            (None, Some(info)) => browser.info = info,
            (None, None) => return Err(BrowserError::Protocol("a hello with no adapter".into())),
        }
        Ok(browser)
    }

    /// How each launch before this browser's exited before its page loaded (empty when
    /// the first launch came up).
    pub fn crashes_at_start(&self) -> &[String] {
        &self.crashes_at_start
    }

    /// Starts Chromium on `page` (a path with its query, `index.html?test`) of a static
    /// site served from `root` on 127.0.0.1, for a page that tests itself: it posts what
    /// it finds to `/report/NAME`, which [`Browser::report`] waits for. There is no
    /// backend page, so [`Browser::compile`] and [`Browser::run`] get no answer. Returns
    /// once Chromium has asked for the page; one that exits before then is launched again,
    /// as [`Browser::start`] does.
    pub fn open_site(root: &std::path::Path, page: &str) -> Result<Browser, BrowserError> {
        Browser::launch_until(Some(root), page, "ask for the page", Server::asked).map(|(b, ())| b)
    }

    /// Waits (up to the base time limit) for the page to post the report `name`.
    pub fn report(&mut self, name: &str) -> Result<Vec<u8>, BrowserError> {
        let limit = self.timeout;
        self.wait(&format!("report {name}"), limit, Server::report(name))
    }

    /// The page's adapter, features and limits.
    pub fn info(&self) -> &PageInfo {
        &self.info
    }

    /// The process id of Chromium (the leader of its process group).
    pub fn pid(&self) -> u32 {
        self.chromium.pid()
    }

    /// Chromium's temporary directory (its profile and log), removed on drop.
    pub fn profile_dir(&self) -> Option<std::path::PathBuf> {
        self.chromium.dir()
    }

    /// Chromium's version and the page's adapter, for reports, with the crashes at launch
    /// it went past, if any ([`Browser::crashes_at_start`]).
    pub fn describe(&self) -> String {
        let version = match self.info.browser_version.as_str() {
            "" => self.info.user_agent.as_str(),
            v => v,
        };
        let adapter: Vec<&str> = ["vendor", "architecture", "description"]
            .iter()
            .filter_map(|k| self.info.adapter.get(*k).map(String::as_str))
            .filter(|v| !v.is_empty())
            .collect();
        let mut d = format!("{version}, Dawn/Tint on {}", adapter.join(" "));
        if !self.crashes_at_start.is_empty() {
            let n = self.crashes_at_start.len();
            let s = if n == 1 { "" } else { "es" };
            d.push_str(&format!(
                " (started after {n} crash{s} at launch: {})",
                self.crashes_at_start.join(", ")
            ));
        }
        d
    }

    /// The most cases one batch may hold on the page's device.
    pub fn max_cases(&self) -> usize {
        let limits = &self.info.limits;
        let by_dispatch =
            limits.max_compute_workgroups_per_dimension * u64::from(crate::shaders::WORKGROUP_SIZE);
        let by_binding =
            limits.max_storage_buffer_binding_size / std::mem::size_of::<GpuCase>() as u64;
        by_dispatch.min(by_binding) as usize
    }

    /// Waits for `take` to find what the page posted, doing `doing`, for at most `limit`;
    /// fails if Chromium exits, a signal arrives or the page reports its device lost.
    fn wait<T>(
        &mut self,
        doing: &str,
        limit: Duration,
        mut take: impl FnMut(&mut server::State) -> Option<T>,
    ) -> Result<T, BrowserError> {
        let deadline = Instant::now() + limit;
        loop {
            if let Some(t) = self.server.wait(Duration::from_millis(50), &mut take) {
                return Ok(t);
            }
            if let Some(event) = self.server.events().into_iter().next() {
                return Err(BrowserError::Page(event));
            }
            if interrupt::interrupted() {
                self.chromium.stop();
                return Err(BrowserError::Interrupted);
            }
            if let Some(why) = self.chromium.exited() {
                return Err(BrowserError::Exited {
                    why,
                    doing: doing.to_string(),
                    log: self.chromium.log_tail(),
                });
            }
            if Instant::now() >= deadline {
                return Err(BrowserError::Timeout {
                    doing: doing.to_string(),
                    seconds: limit.as_secs(),
                });
            }
        }
    }

    /// Hands the page a job and waits up to `limit` for its reply.
    fn job(
        &mut self,
        mut header: serde_json::Value,
        data: Vec<u8>,
        doing: &str,
        limit: Duration,
    ) -> Result<Vec<u8>, BrowserError> {
        let id = self.next_job;
        self.next_job += 1;
        header["id"] = id.into();
        self.server.submit(
            id,
            Job {
                header: header.to_string(),
                data,
            },
        );
        match self.wait(doing, limit, Server::reply(id))? {
            Reply::Result(bytes) => Ok(bytes),
            Reply::Error(message) => Err(BrowserError::Page(message)),
        }
    }

    /// Compiles `module` on Tint: `createShaderModule`, `getCompilationInfo`, and each of
    /// its pipelines. Tint's refusals are in the result, not an error.
    pub fn compile(&mut self, module: &Module) -> Result<Compiled, BrowserError> {
        self.compile_job(module, None)
    }

    fn compile_job(
        &mut self,
        module: &Module,
        kernel: Option<u64>,
    ) -> Result<Compiled, BrowserError> {
        let header = serde_json::json!({
            "kind": "compile",
            "name": module.name,
            "code": module.code,
            "pipelines": module.pipelines,
            "kernel": kernel,
        });
        let limit = self.timeout;
        let reply = self.job(
            header,
            Vec::new(),
            &format!("compile {}", module.name),
            limit,
        )?;
        serde_json::from_slice(&reply).map_err(|e| {
            BrowserError::Protocol(format!("compilation info that does not parse: {e}"))
        })
    }

    /// Builds the conformance kernel on `library` (the WGSL of the Phong functions) on
    /// the page. Any Tint error fails it; warnings are kept in [`Kernel::messages`].
    pub fn kernel(&mut self, library: &str) -> Result<Kernel, BrowserError> {
        let id = self.next_job;
        let module = Module {
            name: "the conformance kernel".into(),
            code: crate::shaders::kernel_wgsl(library),
            pipelines: vec![Pipeline::compute("conformance_main")],
        };
        let compiled = self.compile_job(&module, Some(id))?;
        let errors = compiled.all_errors();
        if !errors.is_empty() {
            return Err(BrowserError::Compile {
                name: module.name,
                errors,
            });
        }
        Ok(Kernel {
            id,
            messages: compiled.messages,
        })
    }

    /// Runs `kernel` on every case of `batch` and reads the results back.
    pub fn run(&mut self, kernel: &Kernel, batch: &Batch) -> Result<Vec<GpuResult>, BrowserError> {
        let parts: [&[u8]; 4] = [
            bytemuck::cast_slice(&batch.cases),
            bytemuck::cast_slice(&batch.directional),
            bytemuck::cast_slice(&batch.point),
            bytemuck::cast_slice(&batch.spot),
        ];
        let header = serde_json::json!({
            "kind": "run",
            "kernel": kernel.id,
            "cases": batch.cases.len(),
            "sizes": parts.map(<[u8]>::len),
        });
        let limit = self.timeout + Duration::from_micros(20) * batch.cases.len() as u32;
        let data = parts.concat();
        let doing = format!("run a batch of {} cases", batch.cases.len());
        let bytes = self.job(header, data, &doing, limit)?;
        let want = batch.cases.len() * std::mem::size_of::<GpuResult>();
        if bytes.len() != want {
            return Err(BrowserError::Protocol(format!(
                "{} bytes of results for {} cases ({want} expected)",
                bytes.len(),
                batch.cases.len()
            )));
        }
        Ok(bytemuck::pod_collect_to_vec(&bytes))
    }
}

impl std::fmt::Debug for Browser {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Browser")
            .field("pid", &self.pid())
            .field("describe", &self.describe())
            .finish()
    }
}
