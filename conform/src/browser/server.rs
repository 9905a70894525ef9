//! The page's only server: plain HTTP/1.1 on 127.0.0.1 (a random port), one request per
//! connection, served on a thread of its own. It serves the page and hands it jobs; the
//! page posts their results back. Nothing but the page's own requests is answered.

use std::collections::HashMap;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The page and its script.
const PAGE_HTML: &str = include_str!("page.html");
const PAGE_JS: &str = include_str!("page.js");
/// The WebGPU code the page (and the live demo) runs: `conform/src/browser/webgpu.js`.
pub const WEBGPU_JS: &str = include_str!("webgpu.js");

const JS: &str = "text/javascript; charset=utf-8";

/// How long `GET /job` waits for a job before it answers `idle` (the page asks again).
const LONG_POLL: Duration = Duration::from_secs(5);
/// The most a request's body may hold (a result of 4M cases is 128 MiB).
const MAX_BODY: usize = 256 << 20;
/// How long one request may take to arrive and to be answered.
const IO_TIMEOUT: Duration = Duration::from_secs(30);

/// A job for the page: its JSON header, and the bytes `GET /job/ID/data` returns.
pub(super) struct Job {
    pub header: String,
    pub data: Vec<u8>,
}

/// What the page posted about a job.
#[derive(Debug)]
pub(super) enum Reply {
    /// `POST /job/ID/result`: the body.
    Result(Vec<u8>),
    /// `POST /job/ID/error`: the page's message.
    Error(String),
}

/// What the server and the waiting caller share.
#[derive(Default)]
pub(super) struct State {
    /// Job ids handed out in order; the next one the page has not fetched yet.
    queued: Option<(u64, Arc<Job>)>,
    /// Jobs the page has fetched, whose data it may still ask for.
    fetched: HashMap<u64, Arc<Job>>,
    replies: HashMap<u64, Reply>,
    /// `POST /hello`: the page's adapter, or why it has none.
    hello: Option<String>,
    /// `POST /event`: device lost, uncaptured errors.
    events: Vec<String>,
    /// `POST /report/NAME`: what a page of a served directory reports (its tests).
    reports: HashMap<String, Vec<u8>>,
    /// Whether any request has arrived (the browser asked for its page).
    asked: bool,
}

/// The server thread and what it shares with the caller.
pub(super) struct Server {
    port: u16,
    shared: Arc<(Mutex<State>, Condvar)>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Server {
    /// Binds 127.0.0.1 on a port the system picks and starts serving phongkit's page, and
    /// the files under `root` (a static page and its assets) where given.
    pub fn start(root: Option<PathBuf>) -> std::io::Result<Server> {
        let listener = TcpListener::bind(("127.0.0.1", 0))?;
        let port = listener.local_addr()?.port();
        listener.set_nonblocking(true)?;
        let shared = Arc::new((Mutex::new(State::default()), Condvar::new()));
        let stop = Arc::new(AtomicBool::new(false));
        let thread = {
            let (shared, stop) = (shared.clone(), stop.clone());
            std::thread::Builder::new()
                .name("phongkit-browser-server".into())
                .spawn(move || serve(&listener, &shared, &stop, root.as_deref()))?
        };
        Ok(Server {
            port,
            shared,
            stop,
            thread: Some(thread),
        })
    }

    /// The page's address.
    pub fn url(&self) -> String {
        format!("http://127.0.0.1:{}/", self.port)
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, State> {
        self.shared.0.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Queues `job` as job `id` for the page's next `GET /job`.
    pub fn submit(&self, id: u64, job: Job) {
        self.lock().queued = Some((id, Arc::new(job)));
        self.shared.1.notify_all();
    }

    /// Waits up to `step` for something the page posted: `take` returns it once there.
    pub fn wait<T>(
        &self,
        step: Duration,
        mut take: impl FnMut(&mut State) -> Option<T>,
    ) -> Option<T> {
        let deadline = Instant::now() + step;
        let mut state = self.lock();
        loop {
            if let Some(t) = take(&mut state) {
                return Some(t);
            }
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return None;
            }
            state = self
                .shared
                .1
                .wait_timeout(state, left)
                .unwrap_or_else(|e| e.into_inner())
                .0;
        }
    }

    /// `Some` once the browser has asked for anything (its page).
    pub fn asked(state: &mut State) -> Option<()> {
        state.asked.then_some(())
    }

    /// The page's hello, once it has posted it.
    pub fn hello(state: &mut State) -> Option<String> {
        state.hello.take()
    }

    /// The page's reply to job `id`, once it has posted it.
    pub fn reply(id: u64) -> impl FnMut(&mut State) -> Option<Reply> {
        move |state| {
            let reply = state.replies.remove(&id)?;
            state.fetched.remove(&id);
            Some(reply)
        }
    }

    /// The report `name` a page posted, once it has.
    pub fn report(name: &str) -> impl FnMut(&mut State) -> Option<Vec<u8>> + '_ {
        move |state| state.reports.remove(name)
    }

    /// The events (device lost, uncaptured errors) the page has posted so far.
    pub fn events(&self) -> Vec<String> {
        std::mem::take(&mut self.lock().events)
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        self.shared.1.notify_all();
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

/// Accepts connections until `stop`, one at a time (the page makes one request at a time).
fn serve(
    listener: &TcpListener,
    shared: &(Mutex<State>, Condvar),
    stop: &AtomicBool,
    root: Option<&Path>,
) {
    while !stop.load(Ordering::SeqCst) {
        match listener.accept() {
            Ok((stream, peer)) if peer.ip().is_loopback() => {
                // A request that fails (the page went away mid-request) is the page's
                // problem: the caller sees the missing reply as a timeout or a crash.
                let _ = handle(stream, shared, stop, root);
            }
            Ok(_) => {}
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {
                std::thread::sleep(Duration::from_millis(2));
            }
            Err(_) => std::thread::sleep(Duration::from_millis(20)),
        }
    }
}

/// One request: `(method, path, body)`.
fn read_request(stream: &TcpStream) -> std::io::Result<(String, String, Vec<u8>)> {
    let mut reader = BufReader::new(stream);
    let mut line = String::new();
    reader.read_line(&mut line)?;
    let mut words = line.split_whitespace();
    let method = words.next().unwrap_or_default().to_string();
    let path = words.next().unwrap_or_default().to_string();
    let mut length = 0usize;
    loop {
        let mut header = String::new();
        if reader.read_line(&mut header)? == 0 || header == "\r\n" || header == "\n" {
            break;
        }
        if let Some((name, value)) = header.split_once(':')
            && name.eq_ignore_ascii_case("content-length")
        {
            length = value.trim().parse().unwrap_or(0);
        }
    }
    if length > MAX_BODY {
        return Err(std::io::Error::other("request body too large"));
    }
    let mut body = vec![0; length];
    reader.read_exact(&mut body)?;
    Ok((method, path, body))
}

fn respond(mut stream: &TcpStream, status: &str, kind: &str, body: &[u8]) -> std::io::Result<()> {
    write!(
        stream,
        "HTTP/1.1 {status}\r\nContent-Type: {kind}\r\nContent-Length: {}\r\n\
         Cache-Control: no-store\r\nConnection: close\r\n\r\n",
        body.len()
    )?;
    stream.write_all(body)?;
    stream.flush()
}

/// The file under `root` that `path` names (its query dropped), if it is one: no `..`,
/// no hidden names.
fn static_file(root: &Path, path: &str) -> Option<(PathBuf, &'static str)> {
    let path = path.split(['?', '#']).next().unwrap_or_default();
    let relative = path.trim_start_matches('/');
    let relative = if relative.is_empty() {
        "index.html"
    } else {
        relative
    };
    if relative
        .split('/')
        .any(|s| s.is_empty() || s.starts_with('.'))
    {
        return None;
    }
    let file = root.join(relative);
    let kind = match file.extension().and_then(|e| e.to_str()) {
        Some("html") => "text/html; charset=utf-8",
        Some("js" | "mjs") => JS,
        Some("json") => "application/json",
        Some("css") => "text/css",
        Some("png") => "image/png",
        Some("wgsl" | "txt") => "text/plain; charset=utf-8",
        _ => "application/octet-stream",
    };
    file.is_file().then_some((file, kind))
}

fn handle(
    stream: TcpStream,
    shared: &(Mutex<State>, Condvar),
    stop: &AtomicBool,
    root: Option<&Path>,
) -> std::io::Result<()> {
    stream.set_nonblocking(false)?;
    stream.set_read_timeout(Some(IO_TIMEOUT))?;
    stream.set_write_timeout(Some(IO_TIMEOUT))?;
    let (method, path, body) = read_request(&stream)?;
    let (lock, wake) = shared;
    let state = || lock.lock().unwrap_or_else(|e| e.into_inner());
    if !std::mem::replace(&mut state().asked, true) {
        wake.notify_all();
    }
    let text = |body: Vec<u8>| String::from_utf8_lossy(&body).into_owned();
    let ok = |stream: &TcpStream| respond(stream, "200 OK", "text/plain", b"ok");
    let segments: Vec<&str> = path.trim_start_matches('/').split('/').collect();
    match (method.as_str(), segments.as_slice()) {
        ("GET", [""] | ["page.html"]) => respond(
            &stream,
            "200 OK",
            "text/html; charset=utf-8",
            PAGE_HTML.as_bytes(),
        ),
        ("GET", ["page.js"]) => respond(&stream, "200 OK", JS, PAGE_JS.as_bytes()),
        ("GET", ["webgpu.js"]) => respond(&stream, "200 OK", JS, WEBGPU_JS.as_bytes()),
        ("POST", ["hello"]) => {
            state().hello = Some(text(body));
            wake.notify_all();
            ok(&stream)
        }
        ("POST", ["event"]) => {
            state().events.push(text(body));
            wake.notify_all();
            ok(&stream)
        }
        ("GET", ["job"]) => {
            let deadline = Instant::now() + LONG_POLL;
            let mut s = state();
            let header = loop {
                if let Some((id, job)) = s.queued.take() {
                    let header = job.header.clone();
                    s.fetched.insert(id, job);
                    break header;
                }
                let left = deadline.saturating_duration_since(Instant::now());
                if left.is_zero() || stop.load(Ordering::SeqCst) {
                    break r#"{"kind":"idle"}"#.to_string();
                }
                s = wake
                    .wait_timeout(s, left)
                    .unwrap_or_else(|e| e.into_inner())
                    .0;
            };
            drop(s);
            respond(&stream, "200 OK", "application/json", header.as_bytes())
        }
        ("GET", ["job", id, "data"]) => {
            let job = id
                .parse()
                .ok()
                .and_then(|id: u64| state().fetched.get(&id).cloned());
            match job {
                Some(job) => respond(&stream, "200 OK", "application/octet-stream", &job.data),
                None => respond(&stream, "404 Not Found", "text/plain", b"no such job"),
            }
        }
        ("POST", ["job", id, what @ ("result" | "error")]) => {
            let Ok(id) = id.parse::<u64>() else {
                return respond(&stream, "404 Not Found", "text/plain", b"no such job");
            };
            let reply = match *what {
                "result" => Reply::Result(body),
                _ => Reply::Error(text(body)),
            };
            state().replies.insert(id, reply);
            wake.notify_all();
            ok(&stream)
        }
        ("POST", ["report", name]) => {
            state().reports.insert(name.to_string(), body);
            wake.notify_all();
            ok(&stream)
        }
        ("GET", _) => match root.and_then(|root| static_file(root, &path)) {
            Some((file, kind)) => respond(&stream, "200 OK", kind, &std::fs::read(file)?),
            None => respond(&stream, "404 Not Found", "text/plain", b"not found"),
        },
        _ => respond(&stream, "404 Not Found", "text/plain", b"not found"),
    }
}
