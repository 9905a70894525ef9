//! The Vulkan driver choice: SwiftShader (from Debian's chromium) passes the interval
//! verdict as lavapipe does, is chosen by name (lavapipe stays the default even when the
//! loader lists SwiftShader first), and a missing driver is one line naming its package.

use crate::common::tools::{phongkit_ok, scratch};

fn report(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn swiftshader_passes_the_interval_verdict_and_the_report_names_it() {
    let dir = scratch("driver-swiftshader");
    let path = dir.join("swiftshader.json");
    phongkit_ok(&[
        "conform",
        "--cases",
        "20000",
        "--driver",
        "swiftshader",
        "--backends",
        "wgsl,spirv,glsl",
        "--report",
        path.to_str().unwrap(),
    ]);
    let r = report(&path);
    assert!(
        r["adapter"]
            .as_str()
            .unwrap()
            .starts_with("SwiftShader Device"),
        "{r}"
    );
    assert_eq!(r["passed"], true);
    for b in ["wgsl", "spirv", "glsl"] {
        assert_eq!(r["backends"][b]["failures"], 0, "{b}");
        assert!(r["backends"][b]["cases"].as_u64().unwrap() > 20000, "{b}");
    }
}

#[test]
fn lavapipe_is_chosen_by_name_when_swiftshader_is_listed_too() {
    let icd = phongkit_conform::gpu::Driver::SWIFTSHADER_ICD;
    assert!(
        std::path::Path::new(icd).is_file(),
        "{icd} is missing: run `bash scripts/setup-system.sh` (apt-get install chromium)"
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_phongkit"))
        .args(["conform", "--cases", "100", "--backends", "wgsl"])
        .env("VK_ADD_DRIVER_FILES", icd)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.lines().next().unwrap().contains("on llvmpipe"),
        "{stdout}"
    );
}

#[test]
fn a_missing_driver_is_one_line_naming_its_package() {
    // Driver files the caller chose, without SwiftShader: the command keeps them.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_phongkit"))
        .args(["conform", "--cases", "10", "--driver", "swiftshader"])
        .env("VK_ADD_DRIVER_FILES", "/nonexistent/icd.json")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(stderr.contains("apt-get install chromium"), "{stderr}");
}
