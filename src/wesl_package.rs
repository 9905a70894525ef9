//! The library as a WESL package for the [`wesl`] crate: register [`PACKAGE`] with the
//! compiler and import from `phongkit::phong`, e.g.
//! `import phongkit::phong::{PhongMaterial, phong_point};`. The module is
//! `wgsl/phong.wgsl` itself (the precise library). The compiler mangles imported names
//! into its output, so they cannot collide with a user's own.
//!
//! ```
//! let mut compiler = wesl::Wesl::new("shaders");
//! compiler.add_package(&phongkit::wesl_package::PACKAGE);
//! assert_eq!(phongkit::wesl_package::PACKAGE.root.submodules[0].name, "phong");
//! ```

use wesl::{CodegenModule, CodegenPkg};

/// `phongkit::phong`: the library's source.
static PHONG: CodegenModule = CodegenModule {
    name: "phong",
    source: crate::WGSL,
    submodules: &[],
};

/// The package's root module, `phongkit`, holding `phong`.
static ROOT: CodegenModule = CodegenModule {
    name: "phongkit",
    source: "",
    submodules: &[&PHONG],
};

/// The package: add it with `wesl::Wesl::add_package(&PACKAGE)`.
pub static PACKAGE: CodegenPkg = CodegenPkg {
    crate_name: "phongkit",
    root: &ROOT,
    dependencies: &[],
};
