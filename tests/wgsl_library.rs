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
