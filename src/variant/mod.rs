//! Variants of the library: the same public functions with other formulations, each
//! written once in WGSL (`wgsl/variants/*.wgsl`) as the functions it replaces in
//! `wgsl/phong.wgsl`, with a Rust mirror in [`crate::reference::variants`].
//!
//! A variant's library is composed, not copied: the base library with the replaced
//! functions taken out and the variant's file appended (WGSL declarations may come in any
//! order), so every function a variant does not replace is the library's own text.

use glam::{DVec3, Vec3};

use crate::reference::{self, variants};
use crate::scene::{Fragment, Lights};

/// One implementation of the library's public functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variant {
    /// `wgsl/phong.wgsl` as it is: the default.
    Precise,
    /// Scale-safe length, normalisation and attenuation (`wgsl/variants/stable.wgsl`).
    Stable,
    /// inverseSqrt normalisation without the zero guard (`wgsl/variants/fast.wgsl`).
    /// Precondition: no vector it normalises is zero.
    Fast,
    /// Half-vector specular, exponent 4 * shininess (`wgsl/variants/blinn_phong.wgsl`).
    BlinnPhong,
    /// Repeated squaring for integer shininess, Schlick's approximation otherwise
    /// (`wgsl/variants/pow_int.wgsl`).
    PowInt,
    /// Diffuse and specular terms in half precision (`wgsl/variants/f16.wgsl`). Needs a
    /// device with `Features::SHADER_F16`, and a target with f16 (WGSL, SPIR-V, MSL).
    F16,
}

impl Variant {
    /// Every variant, the default first.
    pub const ALL: [Variant; 6] = [
        Variant::Precise,
        Variant::Stable,
        Variant::Fast,
        Variant::BlinnPhong,
        Variant::PowInt,
        Variant::F16,
    ];

    /// Its command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Variant::Precise => "precise",
            Variant::Stable => "stable",
            Variant::Fast => "fast",
            Variant::BlinnPhong => "blinn-phong",
            Variant::PowInt => "pow-int",
            Variant::F16 => "f16",
        }
    }

    /// Looks a variant up by its command-line name.
    ///
    /// ```
    /// use phongkit::variant::Variant;
    ///
    /// let stable = Variant::from_name("stable").unwrap();
    /// // The library with the stable variant's functions in place of the precise ones.
    /// let wgsl = stable.wgsl();
    /// assert!(wgsl.contains("fn phong_stable_max_abs"));
    /// assert_eq!(wgsl.matches("fn phong_safe_normalize(").count(), 1);
    /// assert!(Variant::from_name("f64").is_none());
    /// ```
    pub fn from_name(name: &str) -> Option<Variant> {
        Variant::ALL.into_iter().find(|v| v.name() == name)
    }

    /// The command-line names of every variant, comma separated (for error messages).
    pub fn names() -> String {
        Variant::ALL.map(Variant::name).join(", ")
    }

    /// The WGSL file of the functions it replaces (none for the default).
    pub fn file(self) -> Option<&'static str> {
        match self {
            Variant::Precise => None,
            Variant::Stable => Some("wgsl/variants/stable.wgsl"),
            Variant::Fast => Some("wgsl/variants/fast.wgsl"),
            Variant::BlinnPhong => Some("wgsl/variants/blinn_phong.wgsl"),
            Variant::PowInt => Some("wgsl/variants/pow_int.wgsl"),
            Variant::F16 => Some("wgsl/variants/f16.wgsl"),
        }
    }

    /// The WGSL text of the functions it replaces (empty for the default).
    pub fn replacements(self) -> &'static str {
        match self {
            Variant::Precise => "",
            Variant::Stable => include_str!("../../wgsl/variants/stable.wgsl"),
            Variant::Fast => include_str!("../../wgsl/variants/fast.wgsl"),
            Variant::BlinnPhong => include_str!("../../wgsl/variants/blinn_phong.wgsl"),
            Variant::PowInt => include_str!("../../wgsl/variants/pow_int.wgsl"),
            Variant::F16 => include_str!("../../wgsl/variants/f16.wgsl"),
        }
    }

    /// Its library: `wgsl/phong.wgsl` with the replaced functions swapped in.
    pub fn wgsl(self) -> String {
        let Some(file) = self.file() else {
            return crate::WGSL.to_string();
        };
        let replaced: Vec<&str> = functions(self.replacements())
            .iter()
            .map(|f| f.name)
            .collect();
        let mut base = crate::WGSL.to_string();
        // Take the replaced functions out, last first so the spans stay valid.
        for f in functions(crate::WGSL).iter().rev() {
            if replaced.contains(&f.name) {
                base.replace_range(f.start..f.end, "");
            }
        }
        // Directives (`enable f16;`) must come before every declaration: they go first.
        let (directives, replacements): (Vec<&str>, Vec<&str>) = self
            .replacements()
            .lines()
            .partition(|l| l.starts_with("enable "));
        let directives: String = directives.iter().map(|d| format!("{d}\n")).collect();
        format!(
            "{directives}// phongkit variant `{name}`: wgsl/phong.wgsl with {list} replaced by {file}.\n\
             // Composed by phongkit (`phongkit export --variant {name} --target wgsl`); do not edit.\n\
             {base}\n{replacements}\n",
            name = self.name(),
            list = replaced.join(", "),
            replacements = replacements.join("\n"),
        )
    }

    /// The unclamped colour of a fragment by the variant's f32 mirror.
    pub fn shade_unclamped(self, lights: &Lights, fragment: &Fragment) -> Vec3 {
        match self {
            Variant::Precise => reference::f32::shade_unclamped(lights, fragment),
            Variant::Stable => variants::stable::f32::shade_unclamped(lights, fragment),
            Variant::Fast => variants::fast::f32::shade_unclamped(lights, fragment),
            Variant::BlinnPhong => variants::blinn_phong::f32::shade_unclamped(lights, fragment),
            Variant::PowInt => variants::pow_int::f32::shade_unclamped(lights, fragment),
            Variant::F16 => variants::f16::f32::shade_unclamped(lights, fragment),
        }
    }

    /// The unclamped colour by the variant's formulas in f64.
    pub fn shade_unclamped_f64(self, lights: &Lights, fragment: &Fragment) -> DVec3 {
        match self {
            Variant::Precise => reference::f64::shade_unclamped(lights, fragment),
            Variant::Stable => variants::stable::f64::shade_unclamped(lights, fragment),
            Variant::Fast => variants::fast::f64::shade_unclamped(lights, fragment),
            Variant::BlinnPhong => variants::blinn_phong::f64::shade_unclamped(lights, fragment),
            Variant::PowInt => variants::pow_int::f64::shade_unclamped(lights, fragment),
            Variant::F16 => variants::f16::f64::shade_unclamped(lights, fragment),
        }
    }
}

/// A top-level function of a WGSL text: its name and its byte span, from the comment
/// lines above it to the newline after its closing brace.
#[derive(Debug)]
pub(crate) struct WgslFunction<'a> {
    /// The function's name.
    pub(crate) name: &'a str,
    /// Where its comment block (or `fn`) starts.
    pub(crate) start: usize,
    /// One past the newline after its closing brace.
    pub(crate) end: usize,
}

/// The top-level functions of `source` (`fn` at the start of a line), in order.
pub(crate) fn functions(source: &str) -> Vec<WgslFunction<'_>> {
    let mut out = Vec::new();
    let mut line_start = 0;
    let mut comment_start = None;
    while line_start < source.len() {
        let line_end = source[line_start..]
            .find('\n')
            .map_or(source.len(), |i| line_start + i + 1);
        let line = &source[line_start..line_end];
        if line.starts_with("//") {
            comment_start.get_or_insert(line_start);
        } else if let Some(rest) = line.strip_prefix("fn ") {
            let name = &rest[..rest.find('(').unwrap_or(rest.len())];
            let end = body_end(source, line_start);
            out.push(WgslFunction {
                name: name.trim(),
                start: comment_start.unwrap_or(line_start),
                end,
            });
            comment_start = None;
            line_start = end;
            continue;
        } else {
            comment_start = None;
        }
        line_start = line_end;
    }
    out
}

/// One past the newline after the brace that closes the body starting after `from`.
fn body_end(source: &str, from: usize) -> usize {
    let mut depth = 0usize;
    for (i, c) in source[from..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth = depth.saturating_sub(1);
                if depth == 0 {
                    let after = from + i + 1;
                    return source[after..]
                        .find('\n')
                        .map_or(source.len(), |j| after + j + 1);
                }
            }
            _ => {}
        }
    }
    source.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_library_has_its_fifteen_functions() {
        let names: Vec<&str> = functions(crate::WGSL).iter().map(|f| f.name).collect();
        assert_eq!(names.len(), 15, "{names:?}");
        assert_eq!(names[0], "phong_safe_normalize");
        assert_eq!(names[14], "phong_saturate");
    }

    #[test]
    fn a_variant_replaces_only_its_functions() {
        let stable = Variant::Stable.wgsl();
        let count = |text: &str, name: &str| text.matches(&format!("\nfn {name}(")).count();
        for name in ["phong_length", "phong_safe_normalize", "phong_attenuation"] {
            assert_eq!(count(&stable, name), 1, "{name}");
        }
        assert!(stable.contains("m * length(v / m)"));
        assert!(!stable.contains("if (len >= 1.0842022e-19)"));
        // What it does not replace is the library's own text.
        let point = functions(crate::WGSL)
            .into_iter()
            .find(|f| f.name == "phong_point")
            .unwrap();
        assert!(stable.contains(&crate::WGSL[point.start..point.end]));
    }
}
