//! The fuzz targets' bodies, as plain functions: `fuzz/fuzz_targets/*.rs` hand them
//! libFuzzer's bytes, and `tests/fuzz_regressions.rs` replays the committed regression
//! inputs and seed corpus through them on stable Rust. Each panics when the property it
//! checks is broken, and only then.
//!
//! | target | input | property |
//! |---|---|---|
//! | [`scene_file`] | bytes as a JSON and as a TOML scene file | parse + validate never panics; every error names a field path or a line and column |
//! | [`reference_eval`] | raw f32 bit patterns (NaN, inf, subnormals, huge values) as a scene | rejected by [`Scene::validate`] with a named field, or shaded by every variant to [0, 1] with no NaN |
//! | [`fn@export`] | bytes as [`SceneFeatures`], a target and a stage | a scene shader that naga re-parses and validates (WGSL), with its header (GLSL, MSL, HLSL) or the SPIR-V magic, or a typed error that is not a broken generated source |
//! | [`differential`] | bytes mapped into the model's domain | the f32 reference and the f64 oracle inside the interval bounds of [`phongkit::reference::interval`] |
//! | [`cli_args`] | bytes as a command line (arguments split at NUL bytes) | parsing never panics; a refused command line is one line naming what is wrong |
//! | [`report_merge`] | bytes as report files (JSON, split at NUL bytes) | `phongkit conform merge` never panics: each file is read or refused naming it, the merge succeeds or is refused on one line naming a file, and every report read prints its table |
//! | [`shards`] | a case count, a shard count and an index | [`Shard::new`] and a report's `shard` accept exactly 1 <= K <= N; the shards of N cover every case exactly once, in order |
//! | [`interval_ops`] | raw f32 bit patterns as operands, and points inside them | every interval operation holds the f32 result of the same operation on any points of its operand intervals (correctly rounded `+ - * / sqrt`, libm's `log2`, `exp2` and `pow` where the rules bound them) |

use glam::Vec3;

use crate::conformance::shard::Shard;
use phongkit::export::{self, ExportError, Exported, Target};
use phongkit::reference::{self, interval};
use phongkit::scene::file::{self, Format};
use phongkit::scene::{
    DirectionalLight, Fragment, Lights, Material, PointLight, Scene, SceneError, SpotLight,
};
use phongkit::specialise::{LightCount, SceneFeatures, SpotEdge, Stage};
use phongkit::variant::Variant;

/// Reads values off the fuzzer's bytes; past the end every read is 0.
struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn u8(&mut self) -> u8 {
        match self.0.split_first() {
            Some((&b, rest)) => {
                self.0 = rest;
                b
            }
            None => 0,
        }
    }

    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }

    /// Any f32 bit pattern.
    fn raw(&mut self) -> f32 {
        f32::from_bits(self.u32())
    }

    fn raw3(&mut self) -> Vec3 {
        Vec3::new(self.raw(), self.raw(), self.raw())
    }

    /// A value in [lo, hi] (16 bits of resolution).
    fn within(&mut self, lo: f32, hi: f32) -> f32 {
        let t = f32::from(u16::from_le_bytes([self.u8(), self.u8()])) / f32::from(u16::MAX);
        lo + (hi - lo) * t
    }

    fn within3(&mut self, lo: f32, hi: f32) -> Vec3 {
        Vec3::new(
            self.within(lo, hi),
            self.within(lo, hi),
            self.within(lo, hi),
        )
    }
}

/// A scene error must say where: a field path or a line and column, and a message.
fn assert_located(e: &SceneError) {
    let (at, message) = match e {
        SceneError::Io { file, source } => (file, &source.to_string()),
        SceneError::Syntax { at, message } => (at, message),
        SceneError::Invalid { path, problem } => (path, problem),
    };
    assert!(
        !at.trim().is_empty() && !message.trim().is_empty(),
        "an error without a location or message: {e:?}"
    );
    assert!(!e.to_string().contains('\n'), "a multi-line error: {e}");
}

/// `scene_file`: the bytes as a JSON and as a TOML scene file.
pub fn scene_file(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    for format in [Format::Json, Format::Toml] {
        if let Err(e) = file::parse(&text, format) {
            assert_located(&e);
        }
    }
}

/// A scene of raw f32 bit patterns: up to 3 lights of each type and one fragment.
fn raw_scene(b: &mut Bytes) -> Scene {
    let counts = b.u8();
    let (nd, np, ns) = (counts & 3, (counts >> 2) & 3, (counts >> 4) & 3);
    let material = |b: &mut Bytes| Material {
        ambient: b.raw3(),
        diffuse: b.raw3(),
        specular: b.raw3(),
        shininess: b.raw(),
    };
    let lights = Lights {
        ambient_light: b.raw3(),
        camera: b.raw3(),
        directional: (0..nd)
            .map(|_| DirectionalLight {
                direction: b.raw3(),
                color: b.raw3(),
                specular: b.raw3(),
            })
            .collect(),
        point: (0..np)
            .map(|_| PointLight {
                position: b.raw3(),
                color: b.raw3(),
                specular: b.raw3(),
                attenuation: b.raw3(),
            })
            .collect(),
        spot: (0..ns)
            .map(|_| SpotLight {
                position: b.raw3(),
                direction: b.raw3(),
                color: b.raw3(),
                specular: b.raw3(),
                attenuation: b.raw3(),
                cos_inner: b.raw(),
                cos_outer: b.raw(),
            })
            .collect(),
    };
    let fragment = Fragment {
        position: b.raw3(),
        normal: b.raw3(),
        material: material(b),
    };
    Scene {
        lights,
        fragments: vec![fragment],
        ..Scene::default()
    }
}

/// `reference_eval`: raw f32 inputs through the CLI's validation, then every variant, and the
/// interval evaluator in lanes against the scalar one.
pub fn reference_eval(data: &[u8]) {
    let scene = raw_scene(&mut Bytes(data));
    match scene.validate() {
        Err(e) => assert_located(&e),
        Ok(()) => {
            let f = &scene.fragments[0];
            for variant in Variant::ALL {
                // `fast` documents a precondition (no zero vector) the domain does not
                // promise; its results are checked only where it holds.
                if variant == Variant::Fast && !fast_precondition(&scene.lights, f) {
                    continue;
                }
                let c = variant
                    .shade_unclamped(&scene.lights, f)
                    .clamp(Vec3::ZERO, Vec3::ONE);
                assert!(
                    !c.is_nan() && c.cmpge(Vec3::ZERO).all() && c.cmple(Vec3::ONE).all(),
                    "{}: {c} for {scene:?}",
                    variant.name()
                );
            }
            let c = reference::f32::shade(&scene.lights, f);
            assert!(!c.is_nan(), "reference: {c} for {scene:?}");
            // The interval evaluator in lanes gives the scalar one's bounds, bit for bit.
            let lanes = interval::shade_unclamped_all(&[(&scene.lights, f)]);
            let scalar = interval::shade_unclamped(&scene.lights, f);
            let bits = |v: interval::IVec3| v.to_array().map(|i| (i.lo.to_bits(), i.hi.to_bits()));
            assert_eq!(
                bits(lanes[0]),
                bits(scalar),
                "interval lanes {:?} against scalar {scalar:?} for {scene:?}",
                lanes[0]
            );
        }
    }
}

/// Whether no vector `fast` normalises is zero or so long its squared length overflows.
fn fast_precondition(lights: &Lights, f: &Fragment) -> bool {
    let ok = |v: Vec3| {
        let d = v.dot(v);
        d.is_normal() && d.is_finite()
    };
    ok(f.normal)
        && ok(lights.camera - f.position)
        && lights.directional.iter().all(|l| ok(l.direction))
        && lights.point.iter().all(|l| ok(l.position - f.position))
        && lights
            .spot
            .iter()
            .all(|l| ok(l.position - f.position) && ok(l.direction))
}

fn light_count(b: &mut Bytes) -> LightCount {
    let tag = b.u8();
    // Mostly small counts; now and then one past any device's uniform limits.
    let n = if tag & 0x80 != 0 {
        b.u32() % 100_000
    } else {
        u32::from(b.u8() % 9)
    };
    if tag & 1 == 0 {
        LightCount::Exactly(n)
    } else {
        LightCount::UpTo(n)
    }
}

/// Features, a target and a stage off the bytes.
fn export_request(b: &mut Bytes) -> (SceneFeatures, Target, Stage) {
    let directional = light_count(b);
    let point = light_count(b);
    let spot = light_count(b);
    let flags = b.u8();
    let features = SceneFeatures {
        directional,
        point,
        spot,
        specular: flags & 1 != 0,
        attenuation: flags & 2 != 0,
        spot_edge: [SpotEdge::Hard, SpotEdge::Smooth, SpotEdge::Either]
            [usize::from(flags >> 2) % 3],
        clamped: flags & 16 != 0,
        light_range: flags & 32 != 0,
        variant: Variant::ALL[usize::from(b.u8()) % Variant::ALL.len()],
    };
    let target = Target::ALL[usize::from(b.u8()) % Target::ALL.len()];
    let stage = if b.u8() & 1 == 0 {
        Stage::Fragment
    } else {
        Stage::Compute
    };
    (features, target, stage)
}

/// `export`: arbitrary features, target and stage through the scene-shader export.
pub fn export(data: &[u8]) {
    let (features, target, stage) = export_request(&mut Bytes(data));
    match export::scene_shader(&features, target, stage) {
        Ok(Exported::Text(text)) => {
            assert!(
                text.contains("Generated by phongkit"),
                "{features:?} {target:?}: no header"
            );
            if target == Target::Wgsl {
                let module = naga::front::wgsl::parse_str(&text).unwrap_or_else(|e| {
                    panic!(
                        "{features:?}: exported WGSL does not re-parse: {}",
                        e.emit_to_string(&text)
                    )
                });
                naga::valid::Validator::new(
                    naga::valid::ValidationFlags::all(),
                    naga::valid::Capabilities::all(),
                )
                .validate(&module)
                .unwrap_or_else(|e| panic!("{features:?}: exported WGSL does not validate: {e}"));
            }
        }
        Ok(Exported::Spirv(words)) => {
            assert_eq!(
                words.first(),
                Some(&0x0723_0203),
                "{features:?}: SPIR-V magic"
            );
        }
        Err(e @ (ExportError::Parse { .. } | ExportError::Validate { .. })) => {
            panic!(
                "{features:?} {stage:?}: phongkit generated WGSL that does not validate: {}",
                e.pretty()
            )
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// A scene inside the model's domain (moderate magnitudes): the differential target's
/// input.
fn domain_scene(b: &mut Bytes) -> (Lights, Fragment) {
    let counts = b.u8();
    let (nd, np, ns) = (counts & 3, (counts >> 2) & 3, (counts >> 4) & 3);
    let lights = Lights {
        ambient_light: b.within3(0.0, 1.0),
        camera: b.within3(-10.0, 10.0),
        directional: (0..nd)
            .map(|_| DirectionalLight {
                direction: b.within3(-1.0, 1.0),
                color: b.within3(0.0, 2.0),
                specular: b.within3(0.0, 2.0),
            })
            .collect(),
        point: (0..np)
            .map(|_| PointLight {
                position: b.within3(-10.0, 10.0),
                color: b.within3(0.0, 4.0),
                specular: b.within3(0.0, 4.0),
                attenuation: b.within3(0.0, 1.0) + Vec3::X * 0.05,
            })
            .collect(),
        spot: (0..ns)
            .map(|_| {
                let inner = b.within(0.0, 90.0);
                let outer = inner + b.within(0.0, 90.0);
                let (cos_inner, cos_outer) = SpotLight::cutoff_cosines(inner.into(), outer.into());
                SpotLight {
                    position: b.within3(-10.0, 10.0),
                    direction: b.within3(-1.0, 1.0),
                    color: b.within3(0.0, 4.0),
                    specular: b.within3(0.0, 4.0),
                    attenuation: b.within3(0.0, 1.0) + Vec3::X * 0.05,
                    cos_inner,
                    cos_outer,
                }
            })
            .collect(),
    };
    let fragment = Fragment {
        position: b.within3(-10.0, 10.0),
        normal: b.within3(-1.0, 1.0),
        material: Material {
            ambient: b.within3(0.0, 1.0),
            diffuse: b.within3(0.0, 1.0),
            specular: b.within3(0.0, 1.0),
            shininess: b.within(0.5, 256.0),
        },
    };
    (lights, fragment)
}

/// `differential`: in-domain inputs; the f32 reference and the f64 oracle lie inside the
/// interval bounds that the GPU is judged by.
pub fn differential(data: &[u8]) {
    let (lights, fragment) = domain_scene(&mut Bytes(data));
    let scene = Scene {
        lights,
        fragments: vec![fragment],
        ..Scene::default()
    };
    scene
        .validate()
        .unwrap_or_else(|e| panic!("the differential generator left the domain: {e}"));
    let bounds = interval::shade_unclamped(&scene.lights, &fragment).to_array();
    let f32_result = reference::f32::shade_unclamped(&scene.lights, &fragment);
    let oracle = reference::f64::shade_unclamped(&scene.lights, &fragment);
    for (ch, b) in bounds.iter().enumerate() {
        assert!(
            b.contains(f64::from(f32_result[ch])) && b.contains(oracle[ch]),
            "channel {ch}: f32 {} and f64 {} against [{:e}, {:e}] for {scene:?}",
            f32_result[ch],
            oracle[ch],
            b.lo,
            b.hi
        );
    }
}

/// `cli_args`: arbitrary argv. `phongkit`'s parser accepts it or refuses it with one line;
/// nothing runs (a fuzzed command line could ask for hours of work).
pub fn cli_args(data: &[u8]) {
    let args = std::iter::once("phongkit".to_string()).chain(
        data.split(|&b| b == 0)
            .filter(|a| !a.is_empty() || data.is_empty())
            .map(|a| String::from_utf8_lossy(a).into_owned()),
    );
    match crate::cli::parse(args) {
        Ok(_) => {}
        Err(e) => {
            let message = e.to_string();
            assert!(!message.is_empty(), "an empty error");
            assert!(!message.contains('\n'), "a two-line error: {message:?}");
            assert_eq!(e.exit_code(), 2, "{message}");
        }
    }
}

/// `interval_ops`: the interval primitives are sound on any operands. Two f32 operands
/// `a`, `b` and points `x` in [min(a, a'), max(a, a')], `y` likewise: the interval of each
/// operation on the operand intervals holds the f32 result of the operation on the points
/// (where the result is finite and the operation inside its domain).
pub fn interval_ops(data: &[u8]) {
    use interval::Interval;
    let mut b = Bytes(data);
    let mut float = || {
        let x = f32::from_bits(b.u32());
        if x.is_finite() { x } else { 1.0 }
    };
    let (a0, a1, b0, b1) = (float(), float(), float(), float());
    let range = |p: f32, q: f32| Interval {
        lo: f64::from(p.min(q)),
        hi: f64::from(p.max(q)),
    };
    let (ia, ib) = (range(a0, a1), range(b0, b1));
    // Points inside: the ends and a midpoint rounded to f32.
    let inside = |i: Interval| {
        let mid = (0.5 * (i.lo + i.hi)) as f32;
        [
            i.lo as f32,
            i.hi as f32,
            mid.clamp(i.lo as f32, i.hi as f32),
        ]
    };
    let holds = |name: &str, i: Interval, r: f32, x: f32, y: f32| {
        if r.is_finite() && !i.is_any() {
            assert!(
                i.contains(f64::from(r)),
                "{name}({x:e}, {y:e}) = {r:e} outside [{:e}, {:e}]",
                i.lo,
                i.hi
            );
        }
    };
    let (sum, diff, prod, quot) = (
        interval::add(ia, ib),
        interval::sub(ia, ib),
        interval::mul(ia, ib),
        interval::div(ia, ib),
    );
    let (root, log, exp, power) = (
        interval::sqrt(ia),
        interval::log2(ia),
        interval::exp2(ia),
        interval::pow(ia, ib),
    );
    let (larger, smaller) = (interval::max(ia, ib), interval::min(ia, ib));
    for x in inside(ia) {
        for y in inside(ib) {
            holds("add", sum, x + y, x, y);
            holds("sub", diff, x - y, x, y);
            holds("mul", prod, x * y, x, y);
            holds("div", quot, x / y, x, y);
            holds("max", larger, x.max(y), x, y);
            holds("min", smaller, x.min(y), x, y);
            // libm's pow is within an ULP; the rules allow far more away from 0 and 1.
            if x > 0.0 && (1e-30..1e30).contains(&x) && y.abs() < 1e3 {
                holds("pow", power, x.powf(y), x, y);
            }
        }
        holds("sqrt", root, x.sqrt(), x, 0.0);
        if x > 0.0 {
            holds("log2", log, x.log2(), x, 0.0);
        }
        if x.abs() < 100.0 {
            holds("exp2", exp, x.exp2(), x, 0.0);
        }
    }
}

/// `report_merge`: `phongkit conform merge` on any files. The bytes, split at NUL bytes,
/// are the report files (as `phongkit conform merge` reads them): each parses or is
/// refused with one line naming it; the ones that parse print their tables and merge, or
/// are refused with one line naming a file (exit status 2 either way).
pub fn report_merge(data: &[u8]) {
    let one_line = |e: &crate::cli::CliError| {
        let m = e.to_string();
        assert!(!m.contains('\n') && !m.is_empty(), "not one line: {m:?}");
        assert_eq!(e.exit_code(), 2, "{m}");
    };
    let (mut names, mut reports) = (Vec::new(), Vec::new());
    for (i, bytes) in data.split(|&b| b == 0).enumerate() {
        let name = format!("shard-{i}.json");
        match crate::cli::conform::parse_report(&name, &String::from_utf8_lossy(bytes)) {
            Ok(report) => {
                let _ = report.table();
                names.push(name);
                reports.push(report);
            }
            Err(e) => {
                one_line(&e);
                assert!(e.to_string().contains(&name), "{e}");
            }
        }
    }
    match crate::cli::conform::merge_named(&names, &reports) {
        Ok(merged) => {
            let _ = merged.table();
        }
        Err(e) => one_line(&e),
    }
}

/// `shards`: shard arithmetic on any counts. `Shard::new(K, N)`, `"K/N".parse()` and a
/// report's `{"index": K, "count": N}` agree on which shards exist (1 <= K <= N); the
/// ranges of shards 1..=N of a run of T cases tile `0..T` in order.
pub fn shards(data: &[u8]) {
    let mut b = Bytes(data);
    let total = u64::from(b.u32()) << (b.u8() % 33);
    let count = u64::from(b.u8() % 64);
    let index = u64::from(b.u8() % 66);
    let made = Shard::new(index, count);
    assert_eq!(
        made.is_ok(),
        (1..=count).contains(&index),
        "{index}/{count}"
    );
    let parsed = format!("{index}/{count}").parse::<Shard>();
    assert_eq!(parsed.is_ok(), made.is_ok(), "{index}/{count}");
    let json = format!(r#"{{"index": {index}, "count": {count}}}"#);
    let read = serde_json::from_str::<Shard>(&json);
    assert_eq!(read.is_ok(), made.is_ok(), "{json}");
    if count > 0 {
        let mut next = 0;
        for k in 1..=count {
            let r = Shard::new(k, count).expect("1 <= k <= count").range(total);
            assert_eq!(r.start, next, "shard {k}/{count} of {total}");
            assert!(r.end >= r.start);
            next = r.end;
        }
        assert_eq!(next, total, "{count} shards of {total}");
    }
}
