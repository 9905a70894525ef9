//! `wgsl/phong.wgsl` parses and validates with naga, is a pure library, and declares
//! every public name of the API.

use naga::valid::{Capabilities, ValidationFlags, Validator};

fn module() -> naga::Module {
    naga::front::wgsl::parse_str(phongkit::WGSL).expect("wgsl/phong.wgsl parses")
}

#[test]
fn library_validates_with_naga() {
    let module = module();
    Validator::new(ValidationFlags::all(), Capabilities::empty())
        .validate(&module)
        .expect("wgsl/phong.wgsl validates");
}

#[test]
fn library_is_pure_functions_and_structs() {
    let module = module();
    assert!(
        module.entry_points.is_empty(),
        "no entry point in the library"
    );
    assert!(
        module.global_variables.is_empty(),
        "no bindings in the library"
    );
    assert!(module.overrides.is_empty(), "no overrides in the library");
}

#[test]
fn every_public_function_and_struct_is_declared() {
    let module = module();
    let functions: Vec<&str> = module
        .functions
        .iter()
        .filter_map(|(_, f)| f.name.as_deref())
        .collect();
    let mut members: Vec<&str> = Vec::new();
    let mut structs: Vec<&str> = Vec::new();
    for (_, ty) in module.types.iter() {
        if let naga::TypeInner::Struct { members: m, .. } = &ty.inner {
            structs.extend(ty.name.as_deref());
            members.extend(m.iter().filter_map(|m| m.name.as_deref()));
        }
    }
    for name in phongkit::PUBLIC_NAMES {
        assert!(
            functions.contains(name) || structs.contains(name) || members.contains(name),
            "{name} is not declared in wgsl/phong.wgsl"
        );
    }
    assert_eq!(functions.len(), 15, "functions: {functions:?}");
    assert_eq!(structs.len(), 4, "structs: {structs:?}");
}

#[test]
fn public_names_are_safe_for_every_target() {
    // naga's GLSL backend appends `_` to names ending in a digit and renames keywords.
    for name in phongkit::PUBLIC_NAMES {
        assert!(!name.ends_with(|c: char| c.is_ascii_digit()), "{name}");
        assert!(!name.contains("__") && !name.starts_with("gl_"), "{name}");
    }
}

/// Every name the library declares, from naga's module of it.
fn library_names() -> Vec<String> {
    let module = module();
    let mut names: Vec<String> = module
        .types
        .iter()
        .filter_map(|(_, t)| t.name.clone())
        .chain(module.functions.iter().filter_map(|(_, f)| f.name.clone()))
        .chain(module.constants.iter().filter_map(|(_, c)| c.name.clone()))
        .chain(
            module
                .global_variables
                .iter()
                .filter_map(|(_, g)| g.name.clone()),
        )
        .collect();
    names.sort();
    names.dedup();
    names
}

#[test]
fn every_library_name_starts_with_phong_and_a_user_shader_without_it_never_collides() {
    let names = library_names();
    assert!(names.len() >= 19, "{names:?}");
    for n in &names {
        assert!(n.starts_with("phong_") || n.starts_with("Phong"), "{n}");
    }
    // A user shader that declares the names a lighting shader usually has, none with the
    // prefix: prepended, the whole validates.
    let user = r#"
struct Material { ambient: vec3f, diffuse: vec3f, specular: vec3f, shininess: f32 }
struct Light { position: vec3f, color: vec3f }
struct DirectionalLight { direction: vec3f }
struct PointLight { position: vec3f }
struct SpotLight { position: vec3f }
const shininess: f32 = 32.0;
fn safe_normalize(v: vec3f) -> vec3f { return normalize(v); }
fn saturate(c: vec3f) -> vec3f { return clamp(c, vec3f(0.0), vec3f(1.0)); }
fn ambient(a: vec3f) -> vec3f { return a; }
fn diffuse(n: vec3f, l: vec3f) -> f32 { return max(dot(n, l), 0.0); }
fn specular(r: vec3f, v: vec3f, s: f32) -> f32 { return pow(max(dot(r, v), 0.0), s); }
fn attenuation(d: f32) -> f32 { return 1.0 / (1.0 + d * d); }
fn spot_factor(t: f32) -> f32 { return t; }
fn length2(v: vec3f) -> f32 { return dot(v, v); }
fn pow_safe(x: f32, y: f32) -> f32 { return pow(x, y); }
@fragment
fn fs_main(@location(0) n: vec3f) -> @location(0) vec4f {
    let m = PhongMaterial(vec3f(0.1), vec3f(0.5), vec3f(0.9), shininess);
    let sun = PhongDirectionalLight(vec3f(0.0, -1.0, 0.0), vec3f(1.0), vec3f(1.0));
    let c = phong_directional(sun, m, n, vec3f(0.0, 1.0, 0.0)) + vec3f(diffuse(n, n) * attenuation(1.0));
    return vec4f(saturate(c), 1.0);
}
"#;
    let source = format!("{}\n{user}", phongkit::WGSL);
    let module = naga::front::wgsl::parse_str(&source)
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&source)));
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .expect("the library beside unprefixed user names validates");
    // And a user name with the prefix does collide, which is why the rule is stated.
    let clash = format!(
        "{}\nfn phong_length(v: vec3f) -> f32 {{ return 0.0; }}",
        phongkit::WGSL
    );
    assert!(naga::front::wgsl::parse_str(&clash).is_err());
}
