//! The conformance kernel's sources, which every path to a driver builds: the WGSL kernel
//! (appended to a WGSL library) and its GLSL 450 twin (around the committed
//! `glsl/phong-450.glsl`). Both read [`phongkit::layout::Batch`]'s buffers.

/// The WGSL conformance kernel (appended to the library source).
pub const CONFORMANCE_WGSL: &str = include_str!("shaders/conformance.wgsl");

/// Library + kernel: the WGSL the `wgsl`, `spirv` and `browser` backends start from.
pub fn kernel_wgsl(library: &str) -> String {
    format!("{library}\n{CONFORMANCE_WGSL}")
}

/// The GLSL 450 twin of the kernel, which `#include`s `glsl/phong-450.glsl`.
pub const CONFORMANCE_GLSL: &str = include_str!("shaders/conformance.comp");

/// The kernel's workgroup size: `@workgroup_size(64)` in the WGSL kernel and
/// `local_size_x = 64` in the GLSL one (a test reads both).
pub const WORKGROUP_SIZE: u32 = 64;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_kernels_declare_the_one_workgroup_size() {
        let wgsl = format!("@workgroup_size({WORKGROUP_SIZE})");
        let glsl = format!("layout(local_size_x = {WORKGROUP_SIZE}) in;");
        assert_eq!(CONFORMANCE_WGSL.matches(&wgsl).count(), 1, "{wgsl}");
        assert_eq!(CONFORMANCE_GLSL.matches(&glsl).count(), 1, "{glsl}");
    }
}
