//! The ways docs/export.md says to use the committed GLSL includes, each executed:
//! pasting after `#version` (Mesa's own compiler, every include), `#include` through
//! `GL_ARB_shading_language_include` on Mesa, and `#include` through glslang, which needs
//! `-l` (link) or `-V` (SPIR-V) to process include directives.

use crate::common::tools::{run, scratch};
use glow::HasContext;
use phongkit_conform::gl::fragment::{FragmentRunner, arb_include_source};
use phongkit_conform::gl::{Api, Context, GlError, include_text};

const GLSL_DIR: &str = concat!(concat!(env!("CARGO_MANIFEST_DIR"), "/.."), "/glsl");

/// A host shader body calling a point light, after the include.
const FRAGMENT_BODY: &str = "
out vec4 color;
void main() {
    PhongMaterial m = PhongMaterial(vec3(0.1), vec3(0.6, 0.4, 0.2), vec3(0.5), 32.0);
    PhongPointLight light = PhongPointLight(vec3(1.0, 3.0, 1.0), vec3(0.8), vec3(0.8), vec3(1.0, 0.09, 0.032));
    vec3 p = vec3(0.0);
    color = vec4(phong_saturate(phong_ambient(vec3(0.1), m) + phong_point(light, m, p, vec3(0.0, 1.0, 0.0), vec3(0.0, 2.0, 5.0) - p)), 1.0);
}
";

const COMPUTE_BODY: &str = "
layout(local_size_x = 1) in;
layout(std430, binding = 0) buffer Out { vec4 color; };
void main() {
    PhongMaterial m = PhongMaterial(vec3(0.1), vec3(0.6, 0.4, 0.2), vec3(0.5), 32.0);
    PhongPointLight light = PhongPointLight(vec3(1.0, 3.0, 1.0), vec3(0.8), vec3(0.8), vec3(1.0, 0.09, 0.032));
    vec3 p = vec3(0.0);
    color = vec4(phong_saturate(phong_ambient(vec3(0.1), m) + phong_point(light, m, p, vec3(0.0, 1.0, 0.0), vec3(0.0, 2.0, 5.0) - p)), 1.0);
}
";

const ES300: &str = "#version 300 es\nprecision highp float;\nprecision highp int;\n";
const ES310: &str = "#version 310 es\nprecision highp float;\nprecision highp int;\n";

/// (include, context API, `#version` preamble, shader stage, body).
fn hosts() -> [(&'static str, Api, &'static str, u32, &'static str); 4] {
    [
        (
            "330",
            Api::Core33,
            "#version 330 core\n",
            glow::FRAGMENT_SHADER,
            FRAGMENT_BODY,
        ),
        (
            "300es",
            Api::Es30,
            ES300,
            glow::FRAGMENT_SHADER,
            FRAGMENT_BODY,
        ),
        (
            "450",
            Api::Core45,
            "#version 450 core\n",
            glow::COMPUTE_SHADER,
            COMPUTE_BODY,
        ),
        (
            "310es",
            Api::Es31,
            ES310,
            glow::COMPUTE_SHADER,
            COMPUTE_BODY,
        ),
    ]
}

#[test]
fn pasting_each_include_after_version_compiles_on_mesa() {
    for (name, api, preamble, stage, body) in hosts() {
        let ctx = Context::new(api).unwrap();
        let text = include_text(name).unwrap();
        let shader = ctx
            .shader(stage, &format!("{preamble}{text}{body}"))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        // Without the include the same host shader does not compile: the test can fail.
        let e = ctx.shader(stage, &format!("{preamble}{body}")).unwrap_err();
        assert!(matches!(e, GlError::Compile { .. }), "{name}: {e}");
        // SAFETY: the context is current on this thread.
        unsafe { ctx.gl.delete_shader(shader) };
    }
}

#[test]
fn arb_shading_language_include_on_mesa_passes_the_interval_verdict() {
    use phongkit::reference::interval;
    use phongkit_conform::conformance::cases::random_case;
    let runner = FragmentRunner::with_arb_include().unwrap();
    let cases: Vec<_> = (0..2000).map(|i| random_case(41, i)).collect();
    let results = runner.run(&crate::common::batch(&cases)).unwrap();
    for (c, r) in cases.iter().zip(&results) {
        let bounds = interval::shade_unclamped(&c.lights, &c.fragment).to_array();
        for (b, u) in bounds.iter().zip(r.unclamped) {
            assert!(b.contains(u.into()), "{c:?}: {r:?}");
        }
    }
    // Unregistered, the include is an error of the shader.
    let ctx = Context::new(Api::Core33).unwrap();
    let e = ctx
        .shader_with_includes(glow::FRAGMENT_SHADER, &arb_include_source(), &["/phongkit"])
        .unwrap_err();
    assert!(matches!(e, GlError::Compile { .. }), "{e}");
    // Mesa refuses the root as a search path (GL_INVALID_VALUE, an empty log), which is
    // why the includes live under /phongkit.
    ctx.named_string("/phongkit/phong-330.glsl", include_text("330").unwrap())
        .unwrap();
    let e = ctx
        .shader_with_includes(glow::FRAGMENT_SHADER, &arb_include_source(), &["/"])
        .unwrap_err();
    assert!(e.to_string().contains("0x0501"), "{e}");
    // An absolute #include needs no search path: plain glCompileShader resolves it.
    let absolute = arb_include_source().replace(
        "#include \"phong-330.glsl\"",
        "#include \"/phongkit/phong-330.glsl\"",
    );
    ctx.shader(glow::FRAGMENT_SHADER, &absolute).unwrap();
    // ES has no ARB include.
    let es = Context::new(Api::Es30).unwrap();
    assert!(!es.has_shader_include());
}

#[test]
fn glslang_processes_include_directives_only_with_l_or_v() {
    let dir = scratch("glslang-include");
    for (name, _, preamble, stage, body) in hosts() {
        let ext = if stage == glow::FRAGMENT_SHADER {
            "frag"
        } else {
            "comp"
        };
        let src = dir.join(format!("host-{name}.{ext}"));
        std::fs::write(
            &src,
            format!(
                "{preamble}#extension GL_GOOGLE_include_directive : require\n#include \"phong-{name}.glsl\"\n{body}"
            ),
        )
        .unwrap();
        let src = src.to_str().unwrap();
        let include_dir = format!("-I{GLSL_DIR}");
        // Plain: glslang parses but does not process the directive.
        let plain = run("glslangValidator", &[&include_dir, src]);
        let text = String::from_utf8_lossy(&plain.stdout);
        assert!(
            !plain.status.success() && text.contains("Could not process include directive"),
            "{name}: {text}"
        );
        // With -l it does.
        let linked = run("glslangValidator", &["-l", &include_dir, src]);
        assert!(
            linked.status.success(),
            "{name} -l: {}",
            String::from_utf8_lossy(&linked.stdout)
        );
        // With -V (SPIR-V for Vulkan) the 450 and 310 es hosts compile too.
        if name == "450" || name == "310es" {
            let spv = dir.join(format!("{name}.spv"));
            let v = run(
                "glslangValidator",
                &["-V", &include_dir, "-o", spv.to_str().unwrap(), src],
            );
            assert!(
                v.status.success(),
                "{name} -V: {}",
                String::from_utf8_lossy(&v.stdout)
            );
        }
    }
}
