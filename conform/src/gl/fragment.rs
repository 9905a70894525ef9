//! Conformance cases shaded in a fragment shader on the GLSL 330 and ES 300 includes,
//! which have no compute shaders or storage buffers: one pixel per case. The packed
//! cases and lights ([`phongkit::layout::Batch`], the compute kernels' layout) are uploaded as
//! RGBA32F textures, one texel per 16 bytes, and read with `texelFetch`; the shader pastes
//! the include, rebuilds each case's structs and writes the unclamped and clamped colours
//! to two RGBA32F colour attachments, which are read back.

use glow::HasContext;

use super::{Api, Context, GlError, include_text};
use phongkit::layout::Batch;
use phongkit::layout::GpuResult;

/// Texels per row of every input texture, and pixels per row of the output.
const WIDTH: usize = 2048;

/// Which include the fragment shader pastes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    /// `glsl/phong-330.glsl` in an OpenGL 3.3 core context.
    Core330,
    /// `glsl/phong-300es.glsl` in an OpenGL ES 3.0 context.
    Es300,
}

impl Version {
    fn api(self) -> Api {
        match self {
            Version::Core330 => Api::Core33,
            Version::Es300 => Api::Es30,
        }
    }

    /// The `#version` line and, for ES, the precision statements.
    pub fn preamble(self) -> &'static str {
        match self {
            Version::Core330 => "#version 330 core\n",
            Version::Es300 => {
                "#version 300 es\nprecision highp float;\nprecision highp int;\nprecision highp sampler2D;\n"
            }
        }
    }

    fn include(self) -> &'static str {
        include_text(match self {
            Version::Core330 => "330",
            Version::Es300 => "300es",
        })
        .expect("the includes are committed")
    }
}

/// A full-screen triangle from `gl_VertexID`.
const VERTEX: &str = "
void main() {
    vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
    gl_Position = vec4(p, 0.0, 1.0);
}
";

/// The fragment shader after the preamble and the include: the case of this pixel.
const FRAGMENT: &str = "
uniform sampler2D cases;
uniform sampler2D directional_lights;
uniform sampler2D point_lights;
uniform sampler2D spot_lights;
uniform int case_count;
layout(location = 0) out vec4 unclamped;
layout(location = 1) out vec4 clamped;

const int WIDTH = 2048;

vec4 texel(sampler2D t, int i) {
    return texelFetch(t, ivec2(i % WIDTH, i / WIDTH), 0);
}

void main() {
    int c = int(gl_FragCoord.y) * WIDTH + int(gl_FragCoord.x);
    if (c >= case_count) {
        discard;
    }
    int base = c * 8;
    vec4 t2 = texel(cases, base + 2);
    PhongMaterial m = PhongMaterial(texel(cases, base).xyz, texel(cases, base + 1).xyz, t2.xyz, t2.w);
    vec4 position = texel(cases, base + 3);
    vec4 normal = texel(cases, base + 4);
    vec4 camera = texel(cases, base + 5);
    vec4 ambient = texel(cases, base + 6);
    vec4 spots = texel(cases, base + 7);
    vec3 p = position.xyz;
    vec3 view_dir = camera.xyz - p;
    vec3 color = phong_ambient(ambient.xyz, m);
    int offset = int(floatBitsToUint(position.w));
    int count = int(floatBitsToUint(normal.w));
    for (int k = 0; k < count; k++) {
        int i = (offset + k) * 3;
        PhongDirectionalLight l = PhongDirectionalLight(
            texel(directional_lights, i).xyz, texel(directional_lights, i + 1).xyz,
            texel(directional_lights, i + 2).xyz);
        color += phong_directional(l, m, normal.xyz, view_dir);
    }
    offset = int(floatBitsToUint(camera.w));
    count = int(floatBitsToUint(ambient.w));
    for (int k = 0; k < count; k++) {
        int i = (offset + k) * 4;
        PhongPointLight l = PhongPointLight(
            texel(point_lights, i).xyz, texel(point_lights, i + 1).xyz,
            texel(point_lights, i + 2).xyz, texel(point_lights, i + 3).xyz);
        color += phong_point(l, m, p, normal.xyz, view_dir);
    }
    offset = int(floatBitsToUint(spots.x));
    count = int(floatBitsToUint(spots.y));
    for (int k = 0; k < count; k++) {
        int i = (offset + k) * 6;
        vec4 a = texel(spot_lights, i + 4);
        PhongSpotLight l = PhongSpotLight(
            texel(spot_lights, i).xyz, texel(spot_lights, i + 1).xyz,
            texel(spot_lights, i + 2).xyz, texel(spot_lights, i + 3).xyz,
            a.xyz, a.w, texel(spot_lights, i + 5).x);
        color += phong_spot(l, m, p, normal.xyz, view_dir);
    }
    unclamped = vec4(color, 0.0);
    clamped = vec4(phong_saturate(color), 0.0);
}
";

/// The fragment shader for `version` with `include` pasted after the preamble.
pub fn fragment_source(version: Version, include: &str) -> String {
    format!("{}{include}{FRAGMENT}", version.preamble())
}

/// The GLSL 330 fragment shader that `#include`s `phong-330.glsl` (relative: found on
/// the search path) through `GL_ARB_shading_language_include` instead of pasting it.
pub fn arb_include_source() -> String {
    format!(
        "{}#extension GL_ARB_shading_language_include : require\n#include \"phong-330.glsl\"\n{FRAGMENT}",
        Version::Core330.preamble()
    )
}

/// The fragment path compiled on its context.
pub struct FragmentRunner {
    ctx: Context,
    program: glow::Program,
    vertex_array: glow::VertexArray,
    max_size: usize,
}

impl FragmentRunner {
    /// Compiles the vertex and fragment shaders with the committed include of `version`.
    pub fn new(version: Version) -> Result<FragmentRunner, GlError> {
        FragmentRunner::with_include(version, version.include())
    }

    /// As [`FragmentRunner::new`], with `include` in place of the committed file.
    pub fn with_include(version: Version, include: &str) -> Result<FragmentRunner, GlError> {
        let ctx = Context::new(version.api())?;
        let fragment = ctx.shader(glow::FRAGMENT_SHADER, &fragment_source(version, include))?;
        FragmentRunner::link(ctx, version, fragment)
    }

    /// The GLSL 330 path with the include not pasted but `#include`d through
    /// `GL_ARB_shading_language_include`: the committed file registered as the named
    /// string `/phongkit/phong-330.glsl`, the shader compiled with the search path
    /// `/phongkit` (Mesa refuses `/` itself as a search path).
    pub fn with_arb_include() -> Result<FragmentRunner, GlError> {
        let version = Version::Core330;
        let ctx = Context::new(version.api())?;
        ctx.named_string("/phongkit/phong-330.glsl", version.include())?;
        let fragment =
            ctx.shader_with_includes(glow::FRAGMENT_SHADER, &arb_include_source(), &["/phongkit"])?;
        FragmentRunner::link(ctx, version, fragment)
    }

    /// Links `fragment` with the full-screen vertex shader.
    fn link(
        ctx: Context,
        version: Version,
        fragment: glow::Shader,
    ) -> Result<FragmentRunner, GlError> {
        let vertex = ctx.shader(
            glow::VERTEX_SHADER,
            &format!("{}{VERTEX}", version.preamble()),
        )?;
        let (program, _) = ctx.program(&[vertex, fragment])?;
        let gl = &ctx.gl;
        // SAFETY: the context is current on this thread.
        let (vertex_array, max_size) = unsafe {
            let vao = gl.create_vertex_array().map_err(GlError::Run)?;
            let max = gl.get_parameter_i32(glow::MAX_TEXTURE_SIZE).max(0) as usize;
            (vao, max)
        };
        ctx.check("creating the fragment path")?;
        Ok(FragmentRunner {
            ctx,
            program,
            vertex_array,
            max_size,
        })
    }

    /// The renderer and GL version.
    pub fn describe(&self) -> String {
        self.ctx.describe()
    }

    /// The most cases one batch may hold: 8 texels each in textures of at most
    /// `MAX_TEXTURE_SIZE` rows.
    pub fn max_cases(&self) -> usize {
        self.max_size * WIDTH / 8
    }

    /// Shades every case of `batch`, one pixel each.
    pub fn run(&self, batch: &Batch) -> Result<Vec<GpuResult>, GlError> {
        let n = batch.cases.len();
        if n == 0 {
            return Ok(Vec::new());
        }
        if n > self.max_cases() {
            return Err(GlError::Run(format!(
                "{n} cases in one batch, the fragment path takes at most {}",
                self.max_cases()
            )));
        }
        self.ctx.make_current()?;
        let gl = &self.ctx.gl;
        let rows = n.div_ceil(WIDTH);
        // SAFETY: the context is current on this thread; every object is created here
        // and deleted before returning; the read-back slices match the read sizes.
        unsafe {
            gl.use_program(Some(self.program));
            let inputs: [(&str, &[u8]); 4] = [
                ("cases", bytemuck::cast_slice(&batch.cases)),
                (
                    "directional_lights",
                    bytemuck::cast_slice(&batch.directional),
                ),
                ("point_lights", bytemuck::cast_slice(&batch.point)),
                ("spot_lights", bytemuck::cast_slice(&batch.spot)),
            ];
            // Creating a texture binds it to the active unit, so all are created first.
            let mut textures = Vec::new();
            for (_, bytes) in &inputs {
                textures.push(self.data_texture(bytes)?);
            }
            let targets = [
                self.ctx.rgba32f_texture(WIDTH, rows, None)?,
                self.ctx.rgba32f_texture(WIDTH, rows, None)?,
            ];
            for (unit, ((name, _), t)) in (0..).zip(inputs.iter().zip(&textures)) {
                gl.active_texture(glow::TEXTURE0 + unit);
                gl.bind_texture(glow::TEXTURE_2D, Some(*t));
                let location = gl.get_uniform_location(self.program, name);
                gl.uniform_1_i32(location.as_ref(), unit as i32);
            }
            let count = gl.get_uniform_location(self.program, "case_count");
            gl.uniform_1_i32(count.as_ref(), n as i32);
            let framebuffer = self.ctx.framebuffer(&targets)?;
            gl.viewport(0, 0, WIDTH as i32, rows as i32);
            gl.bind_vertex_array(Some(self.vertex_array));
            gl.draw_arrays(glow::TRIANGLES, 0, 3);
            let planes = [
                self.ctx.read_rgba32f(0, WIDTH, rows)?,
                self.ctx.read_rgba32f(1, WIDTH, rows)?,
            ];
            self.ctx.check("the fragment draw")?;
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            gl.delete_framebuffer(framebuffer);
            for t in textures.into_iter().chain(targets) {
                gl.delete_texture(t);
            }
            let [unclamped, clamped] = planes;
            Ok((0..n)
                .map(|i| GpuResult {
                    unclamped: unclamped[i * 4..i * 4 + 4].try_into().expect("4 floats"),
                    clamped: clamped[i * 4..i * 4 + 4].try_into().expect("4 floats"),
                })
                .collect())
        }
    }

    /// `bytes` (a multiple of 16) as an RGBA32F texture `WIDTH` texels wide.
    fn data_texture(&self, bytes: &[u8]) -> Result<glow::Texture, GlError> {
        let texels = (bytes.len() / 16).max(1);
        let rows = texels.div_ceil(WIDTH);
        let mut data = bytes.to_vec();
        data.resize(rows * WIDTH * 16, 0);
        self.ctx.rgba32f_texture(WIDTH, rows, Some(&data))
    }
}

impl Drop for FragmentRunner {
    fn drop(&mut self) {
        if self.ctx.make_current().is_err() {
            return;
        }
        // SAFETY: the context is current; these objects are its own.
        unsafe {
            self.ctx.gl.delete_vertex_array(self.vertex_array);
            self.ctx.gl.delete_program(self.program);
        }
    }
}
