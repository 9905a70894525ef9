//! Every command and code block of README.md, conform/README.md and docs/*.md, run as
//! written. Each page
//! runs in a scratch directory of its own that holds copies of `docs/scenes` and `glsl/`
//! (so a command that writes `docs/...` or `glsl/` touches only the copies), with this
//! build's `phongkit` first on `PATH`:
//!
//! | block | what the test does |
//! |---|---|
//! | ` ```sh ` | runs each line with bash (`#` comments and blank lines skipped); it must succeed |
//! | ` ```console ` | runs each `$ ` line and compares what it prints with the lines below it (times in ms masked) |
//! | ` ```glsl NAME ` | writes the block to `NAME`, for the commands after it (which compile it) |
//! | ` ```rust ` | nothing here: the page is a doctest (`conform/src/lib.rs` includes it) |
//! | ` ```text ` | synopses and formats: every `phongkit` line must show a placeholder |
//!
//! A block right after `<!-- not run: REASON -->` is skipped; the reason must be given.

use std::path::Path;
use std::process::Command;

use crate::common::tools::{Scratch, scratch};

const REPO: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

/// One fenced block: where it starts, its info string, its lines, and the reason it is
/// not run (if it is marked so).
struct Block {
    line: usize,
    lang: String,
    arg: String,
    body: Vec<String>,
    not_run: Option<String>,
}

/// The fenced blocks of a markdown page (fences may be indented, as in list items).
fn blocks(text: &str) -> Vec<Block> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let trimmed = lines[i].trim_start();
        let Some(info) = trimmed.strip_prefix("```") else {
            i += 1;
            continue;
        };
        let indent = lines[i].len() - trimmed.len();
        let mut words = info.split_whitespace();
        let lang = words.next().unwrap_or("").to_string();
        let arg = words.collect::<Vec<_>>().join(" ");
        let not_run = i
            .checked_sub(1)
            .and_then(|p| lines[p].trim().strip_prefix("<!-- not run:"))
            .map(|r| r.trim_end_matches("-->").trim().to_string());
        let start = i;
        let mut body = Vec::new();
        i += 1;
        while i < lines.len() && !lines[i].trim_start().starts_with("```") {
            body.push(lines[i].get(indent..).unwrap_or("").to_string());
            i += 1;
        }
        out.push(Block {
            line: start + 1,
            lang,
            arg,
            body,
            not_run,
        });
        i += 1;
    }
    out
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

/// A scratch directory for one page, with the copies its commands read.
fn workdir(page: &str) -> Scratch {
    let dir = scratch(&format!("docs-{}", page.replace(['/', '.'], "-")));
    copy_dir(
        &Path::new(REPO).join("docs/scenes"),
        &dir.join("docs/scenes"),
    );
    copy_dir(&Path::new(REPO).join("glsl"), &dir.join("glsl"));
    dir
}

/// Runs `line` with bash in `dir`, with this build's `phongkit` first on PATH.
fn bash(dir: &Path, line: &str) -> std::process::Output {
    let bin = Path::new(env!("CARGO_BIN_EXE_phongkit")).parent().unwrap();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    Command::new("bash")
        .args(["-o", "pipefail", "-c", line])
        .current_dir(dir)
        .env("PATH", path)
        .output()
        .expect("bash runs")
}

/// `text` with timings (`304.1 ms`) masked, which no two runs share.
fn masked(text: &str) -> String {
    let words: Vec<&str> = text.split(' ').collect();
    words
        .iter()
        .enumerate()
        .map(|(i, w)| {
            let before_ms = words.get(i + 1).is_some_and(|n| n.starts_with("ms"));
            if before_ms && w.parse::<f64>().is_ok() {
                "N"
            } else {
                w
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// Runs the blocks of `page`; returns how many commands ran.
fn run_page(page: &str) -> usize {
    let text = std::fs::read_to_string(Path::new(REPO).join(page)).unwrap();
    let dir = workdir(page);
    let mut ran = 0;
    for b in blocks(&text) {
        let at = format!("{page}:{}", b.line);
        if let Some(reason) = &b.not_run {
            assert!(reason.len() > 10, "{at}: say why the block is not run");
            continue;
        }
        match b.lang.as_str() {
            "sh" => {
                for line in b.body.iter().map(|l| l.trim()) {
                    if line.is_empty() || line.starts_with('#') {
                        continue;
                    }
                    let out = bash(&dir, line);
                    assert!(
                        out.status.success(),
                        "{at}: `{line}` failed:\n{}{}",
                        String::from_utf8_lossy(&out.stdout),
                        String::from_utf8_lossy(&out.stderr)
                    );
                    ran += 1;
                }
            }
            "console" => {
                let mut lines = b.body.iter().peekable();
                while let Some(line) = lines.next() {
                    let command = line
                        .strip_prefix("$ ")
                        .unwrap_or_else(|| panic!("{at}: a transcript line without `$ `: {line}"));
                    let mut expected = Vec::new();
                    while let Some(l) = lines.next_if(|l| !l.starts_with("$ ")) {
                        expected.push(l.as_str());
                    }
                    let out = bash(&dir, command);
                    let printed = format!(
                        "{}{}",
                        String::from_utf8_lossy(&out.stdout),
                        String::from_utf8_lossy(&out.stderr)
                    );
                    let printed: Vec<String> = printed.lines().map(masked).collect();
                    let expected: Vec<String> = expected.into_iter().map(masked).collect();
                    assert_eq!(printed, expected, "{at}: `{command}`");
                    let error = expected.iter().any(|l| l.starts_with("phongkit: "));
                    assert_eq!(out.status.success(), !error, "{at}: `{command}`'s status");
                    ran += 1;
                }
            }
            "glsl" => {
                assert!(!b.arg.is_empty(), "{at}: name the file: ```glsl NAME");
                std::fs::write(dir.join(&b.arg), b.body.join("\n") + "\n").unwrap();
            }
            "rust" => {
                let lib = include_str!("../../src/lib.rs");
                let from_lib = page
                    .strip_prefix("conform/")
                    .map_or(format!("../../{page}"), |p| format!("../{p}"));
                let included = format!("include_str!(\"{from_lib}\")");
                assert!(lib.contains(&included), "{at}: {page} is not a doctest");
            }
            "text" => {
                for line in b
                    .body
                    .iter()
                    .filter(|l| l.trim_start().starts_with("phongkit "))
                {
                    let placeholder = line.contains('[')
                        || line
                            .split(|c: char| !c.is_ascii_alphanumeric())
                            .any(|w| !w.is_empty() && w.chars().all(|c| c.is_ascii_uppercase()));
                    assert!(placeholder, "{at}: a command in a text block: {line}");
                }
            }
            other => panic!("{at}: a ```{other} block must run or be marked not run"),
        }
    }
    ran
}

fn pages() -> Vec<String> {
    let mut pages = vec!["README.md".to_string(), "conform/README.md".to_string()];
    let mut docs: Vec<String> = std::fs::read_dir(Path::new(REPO).join("docs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".md"))
        .map(|n| format!("docs/{n}"))
        .collect();
    docs.sort();
    pages.extend(docs);
    pages
}

#[test]
fn every_command_in_the_readme_and_docs_runs_as_written() {
    let mut ran = 0;
    for page in pages() {
        ran += run_page(&page);
    }
    // The pages hold two dozen runnable commands: a test that ran none checked nothing.
    assert!(ran >= 20, "only {ran} commands ran");
}

#[test]
fn the_block_parser_sees_markers_and_indented_fences() {
    let page = "intro\n<!-- not run: takes an hour -->\n```sh\nmake bench\n```\n\n  - item\n\n    ```glsl x.frag\n    void main() {}\n    ```\n";
    let b = blocks(page);
    assert_eq!(b.len(), 2);
    assert_eq!(b[0].not_run.as_deref(), Some("takes an hour"));
    assert_eq!((b[1].lang.as_str(), b[1].arg.as_str()), ("glsl", "x.frag"));
    assert_eq!(b[1].body, ["void main() {}"]);
    assert_eq!(
        masked("rendered in 304.1 ms -> a.png"),
        "rendered in N ms -> a.png"
    );
}
