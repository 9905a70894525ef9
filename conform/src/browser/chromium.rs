//! Headless Chromium as a child process: a throw-away profile directory, no network
//! beyond loopback, its own process group, its own temporary directory (`TMPDIR`), and a
//! `Drop` that kills that group and waits for it, so no process is left behind and no
//! temporary directory stays.

use std::fs::File;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use super::BrowserError;

/// The environment variable that names the Chromium to run (default: `chromium` on `PATH`).
pub const CHROMIUM_ENV: &str = "PHONGKIT_CHROMIUM";

/// The flags that give a headless page WebGPU on SwiftShader (Dawn + Tint), with a
/// throw-away profile and nothing resolved but loopback.
fn flags(profile: &std::path::Path) -> Vec<String> {
    [
        "--headless=new",
        "--no-sandbox",
        "--enable-unsafe-webgpu",
        "--enable-features=Vulkan",
        "--use-vulkan=swiftshader",
        "--use-webgpu-adapter=swiftshader",
        "--no-first-run",
        "--no-default-browser-check",
        "--disable-extensions",
        "--disable-sync",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-default-apps",
        "--disable-dev-shm-usage",
        "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
    ]
    .into_iter()
    .map(str::to_string)
    .chain([format!("--user-data-dir={}", profile.display())])
    .collect()
}

/// A running Chromium and its temporary directory (the profile and its log).
pub(super) struct Chromium {
    child: Child,
    program: String,
    dir: Option<tempfile::TempDir>,
    /// Whether [`Chromium::stop`] ran: its process group id may be reused afterwards.
    stopped: bool,
}

impl Chromium {
    /// The program [`Chromium::start`] runs.
    pub fn program() -> String {
        std::env::var(CHROMIUM_ENV).unwrap_or_else(|_| "chromium".to_string())
    }

    /// Starts Chromium on `url`.
    pub fn start(url: &str) -> Result<Chromium, BrowserError> {
        use std::os::unix::process::CommandExt;
        let program = Chromium::program();
        let dir = tempfile::Builder::new()
            .prefix("phongkit-chromium-")
            .tempdir()
            .map_err(|e| BrowserError::Start(format!("a temporary profile directory: {e}")))?;
        let profile = dir.path().join("profile");
        let log = File::create(dir.path().join("chromium.log"))
            .map_err(|e| BrowserError::Start(format!("Chromium's log file: {e}")))?;
        let child = Command::new(&program)
            .args(flags(&profile))
            .arg(url)
            // Chromium makes a directory for its singleton socket in the temporary
            // directory and leaves it there when it is killed; inside ours, it goes
            // with the profile.
            .env("TMPDIR", dir.path())
            .stdin(Stdio::null())
            .stdout(
                log.try_clone()
                    .map_err(|e| BrowserError::Start(e.to_string()))?,
            )
            .stderr(log)
            // Its own process group, so that Drop reaches the helpers it forks, and a
            // terminal's Ctrl-C reaches phongkit, which then kills it.
            .process_group(0)
            .spawn()
            .map_err(|e| match e.kind() {
                std::io::ErrorKind::NotFound => BrowserError::Missing(program.clone()),
                _ => BrowserError::Start(format!("`{program}`: {e}")),
            })?;
        Ok(Chromium {
            child,
            program,
            dir: Some(dir),
            stopped: false,
        })
    }

    /// The process id of the browser (and of its process group).
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Its temporary directory (profile and log).
    pub fn dir(&self) -> Option<PathBuf> {
        self.dir.as_ref().map(|d| d.path().to_path_buf())
    }

    /// `Some(why)` once the browser has exited.
    pub fn exited(&mut self) -> Option<String> {
        match self.child.try_wait() {
            Ok(Some(status)) => Some(format!("`{}` exited ({status})", self.program)),
            Ok(None) => None,
            Err(e) => Some(format!("`{}` could not be waited for: {e}", self.program)),
        }
    }

    /// The last lines of Chromium's own output, for an error message.
    pub fn log_tail(&self) -> String {
        let Some(dir) = &self.dir else {
            return String::new();
        };
        let text = std::fs::read_to_string(dir.path().join("chromium.log")).unwrap_or_default();
        let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
        lines[lines.len().saturating_sub(3)..].join(" | ")
    }

    /// Kills the process group, waits for the browser and for every helper in the group,
    /// and removes the temporary directory. Idempotent.
    pub fn stop(&mut self) {
        if std::mem::replace(&mut self.stopped, true) {
            return;
        }
        let group = self.child.id() as libc::pid_t;
        // SAFETY: kill(2) on our own child's process group; no memory is involved.
        let alive = || unsafe { libc::kill(-group, 0) } == 0;
        // SIGTERM first, so Chromium closes its profile; SIGKILL after a second.
        // SAFETY: as above.
        unsafe { libc::kill(-group, libc::SIGTERM) };
        let deadline = Instant::now() + Duration::from_secs(1);
        while Instant::now() < deadline && self.child.try_wait().ok().flatten().is_none() {
            std::thread::sleep(Duration::from_millis(10));
        }
        // SAFETY: as above.
        unsafe { libc::kill(-group, libc::SIGKILL) };
        let _ = self.child.wait();
        // The helpers are not our children (the system reaps them): wait until the
        // group is empty, within a limit, before the profile directory goes.
        let deadline = Instant::now() + Duration::from_secs(5);
        while alive() && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(10));
        }
        if let Some(dir) = self.dir.take() {
            let _ = dir.close();
        }
    }
}

impl Drop for Chromium {
    fn drop(&mut self) {
        self.stop();
    }
}
