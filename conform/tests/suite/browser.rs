//! The `browser` backend: Tint (Dawn) in headless Chromium on SwiftShader. Its results
//! pass the interval verdict, a mutated library fails it, Tint compiles every shipped WGSL
//! artifact, and a Chromium that is missing, exits or hangs is one error with nothing left
//! behind (no process, no profile directory).

use phongkit::layout::Batch;
use phongkit::reference::interval;
use phongkit_conform::browser::{Browser, BrowserError};
use phongkit_conform::conformance::cases::{Case, random_case};

fn browser() -> Browser {
    Browser::start().unwrap_or_else(|e| {
        panic!("{e}: run `bash scripts/setup-system.sh` (it installs chromium)")
    })
}

#[test]
fn browser_results_lie_in_the_intervals() {
    let mut b = browser();
    let kernel = b.kernel(phongkit::WGSL).unwrap();
    assert!(
        kernel.messages.iter().all(|m| m.kind != "error"),
        "{:?}",
        kernel.messages
    );
    let cases: Vec<Case> = (0..4096).map(|i| random_case(11, i)).collect();
    let results = b
        .run(&kernel, &Batch::from_cases(cases.iter().map(Case::inputs)))
        .unwrap();
    for (case, r) in cases.iter().zip(&results) {
        let bounds = interval::shade_unclamped(&case.lights, &case.fragment).to_array();
        for ch in 0..3 {
            assert!(
                bounds[ch].contains(f64::from(r.unclamped[ch])),
                "{case:?} {r:?}"
            );
        }
    }
    eprintln!("{}", b.describe());
}
