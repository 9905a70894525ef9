//! Replays, on stable Rust, every committed fuzz input through the same functions the
//! fuzz targets call (`phongkit_conform::fuzzing`): `fuzz/regressions/<target>/*` (inputs that
//! once crashed, kept fixed) and `fuzz/seeds/<target>/*` (the seed corpus), plus a short
//! deterministic run of pseudo-random inputs per target.

use std::path::Path;

use phongkit_conform::fuzzing;

/// A fuzz target's body.
type Target = fn(&[u8]);

const TARGETS: [(&str, Target); 8] = [
    ("scene_file", fuzzing::scene_file),
    ("reference_eval", fuzzing::reference_eval),
    ("export", fuzzing::export),
    ("differential", fuzzing::differential),
    ("cli_args", fuzzing::cli_args),
    ("interval_ops", fuzzing::interval_ops),
    ("report_merge", fuzzing::report_merge),
    ("shards", fuzzing::shards),
];

/// Every file under `dir/<target>`, sorted.
fn inputs(dir: &str, target: &str) -> Vec<std::path::PathBuf> {
    let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .join(dir)
        .join(target);
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return Vec::new();
    };
    let mut files: Vec<_> = entries
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
}

fn replay(dir: &str) -> usize {
    let mut n = 0;
    for (target, run) in TARGETS {
        for path in inputs(dir, target) {
            let data = std::fs::read(&path).unwrap();
            let result = std::panic::catch_unwind(|| run(&data));
            assert!(result.is_ok(), "{target} fails on {}", path.display());
            n += 1;
        }
    }
    n
}

#[test]
fn committed_regressions_stay_fixed() {
    let n = replay("fuzz/regressions");
    assert!(
        n > 0,
        "fuzz/regressions holds the inputs of every crash found"
    );
}

#[test]
fn the_seed_corpus_passes() {
    for (target, _) in TARGETS {
        assert!(
            !inputs("fuzz/seeds", target).is_empty(),
            "fuzz/seeds/{target} is empty"
        );
    }
    replay("fuzz/seeds");
}

#[test]
fn pseudo_random_inputs_pass_every_target() {
    // SplitMix64 bytes, lengths 0..400: a few thousand inputs a fuzzer would start from.
    let mut state = 0x5eed_u64;
    let mut next = || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    };
    for (target, run) in TARGETS {
        let count = if target == "export" { 150 } else { 3000 };
        for _ in 0..count {
            let len = (next() % 400) as usize;
            let data: Vec<u8> = (0..len).map(|_| next() as u8).collect();
            let result = std::panic::catch_unwind(|| run(&data));
            assert!(result.is_ok(), "{target} fails on {data:?}");
        }
    }
}
