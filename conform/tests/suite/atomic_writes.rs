//! Output files are atomic: a process killed while it writes leaves the old file or the
//! new one, never a torn one. The tests kill `phongkit` (SIGKILL) at the moment its
//! temporary file exists, i.e. in the middle of the write, and at random moments.

use std::path::Path;
use std::process::{Child, Command};
use std::time::{Duration, Instant};

use crate::common::tools::scratch;

fn spawn(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_phongkit"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap()
}

/// Whether a temporary file of `atomic::write` is in `dir`.
fn temporary_in(dir: &Path) -> bool {
    std::fs::read_dir(dir).unwrap().any(|e| {
        e.unwrap()
            .file_name()
            .to_string_lossy()
            .ends_with(phongkit_conform::atomic::TEMP_SUFFIX)
    })
}

#[test]
fn killing_a_render_while_it_writes_keeps_the_old_image() {
    let dir = scratch("atomic-kill-render");
    let out = dir.join("image.png");
    let old = b"the old image".to_vec();
    let mut killed_mid_write = 0;
    for _ in 0..20 {
        std::fs::write(&out, &old).unwrap();
        let mut child = spawn(&[
            "render",
            "--scene",
            "docs/scenes/four-lights.json",
            "--backend",
            "reference",
            "--size",
            "2048x2048",
            "--out",
            out.to_str().unwrap(),
        ]);
        let start = Instant::now();
        // Kill as soon as the temporary file appears: mid-write (or just before rename).
        while !temporary_in(&dir) && child.try_wait().unwrap().is_none() {
            assert!(start.elapsed() < Duration::from_secs(60), "render hung");
        }
        let mid_write = child.try_wait().unwrap().is_none();
        child.kill().unwrap();
        child.wait().unwrap();
        let now = std::fs::read(&out).unwrap();
        if mid_write && temporary_in(&dir) {
            killed_mid_write += 1;
        }
        // Old, or complete and new: a PNG that decodes to the whole image.
        if now != old {
            let (w, h, rgba) = phongkit_conform::render::image::decode_png(&now)
                .unwrap_or_else(|e| panic!("a torn image: {e}"));
            assert_eq!((w, h, rgba.len()), (2048, 2048, 2048 * 2048 * 4));
        }
        // Temporaries left by the kill are removed before the next round.
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.to_string_lossy()
                .ends_with(phongkit_conform::atomic::TEMP_SUFFIX)
            {
                std::fs::remove_file(p).unwrap();
            }
        }
        if killed_mid_write >= 3 {
            break;
        }
    }
    assert!(
        killed_mid_write >= 1,
        "no kill landed while the temporary file existed"
    );
}

#[test]
fn killing_an_export_at_random_moments_leaves_whole_files() {
    let dir = scratch("atomic-kill-export");
    let committed = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).join("glsl");
    let names = [
        "phong-330.glsl",
        "phong-450.glsl",
        "phong-300es.glsl",
        "phong-310es.glsl",
    ];
    for round in 0..12u64 {
        for name in names {
            std::fs::write(dir.join(name), b"old").unwrap();
        }
        let mut child = spawn(&["export", "--all", "--out-dir", dir.to_str().unwrap()]);
        std::thread::sleep(Duration::from_millis(round * 7 % 60));
        let _ = child.kill();
        child.wait().unwrap();
        for name in names {
            let now = std::fs::read(dir.join(name)).unwrap();
            let new = std::fs::read(committed.join(name)).unwrap();
            assert!(
                now == b"old" || now == new,
                "round {round}: {name} is torn ({} bytes)",
                now.len()
            );
        }
    }
}
