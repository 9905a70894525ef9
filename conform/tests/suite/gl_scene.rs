//! Exported GLSL 330 scene shaders on Mesa's own compiler: `export --stage vertex` and
//! `--stage fragment` link with no unwritten varying, a host binds every block by its
//! stable name with the bytes of `specialise::light_bindings`, `material_binding` and `transform_binding`, and
//! the picture equals the f32 reference pixel by pixel.

use glam::{Vec3, vec3};
use glow::HasContext;
use phongkit::export::{GlslVersion, scene_glsl};
use phongkit::reference;
use phongkit::scene::Fragment;
use phongkit::specialise::{
    SceneFeatures, Stage, light_bindings, material_binding, transform_binding,
};
use phongkit_conform::bench::scenes;
use phongkit_conform::gl::{Api, Context};

const SIZE: i32 = 32;

/// Compiles `vertex` and `fragment` and links them; the link log as well.
fn link(ctx: &Context, vertex: &str, fragment: &str) -> (glow::Program, String) {
    let v = ctx.shader(glow::VERTEX_SHADER, vertex).unwrap();
    let f = ctx.shader(glow::FRAGMENT_SHADER, fragment).unwrap();
    ctx.program(&[v, f]).unwrap()
}

#[test]
fn exported_vertex_and_fragment_stages_link_and_render_the_reference_on_mesa() {
    let scene = scenes::scenes()
        .into_iter()
        .find(|s| s.name == "4 point")
        .unwrap();
    let lights = phongkit::scene::Lights {
        camera: vec3(0.0, 0.0, 3.0),
        ..scene.lights.clone()
    };
    let features = SceneFeatures::of_lights(&lights, true);
    let vertex = scene_glsl(&features, GlslVersion::Core330, Stage::Vertex).unwrap();
    let fragment = scene_glsl(&features, GlslVersion::Core330, Stage::Fragment).unwrap();
    for name in ["phong_world_position", "phong_normal"] {
        assert!(vertex.contains(&format!("out vec3 {name};")), "{vertex}");
        assert!(fragment.contains(&format!("in vec3 {name};")), "{fragment}");
    }
    let ctx = Context::new(Api::Core33).unwrap();
    let (program, log) = link(&ctx, &vertex, &fragment);
    assert!(
        !log.contains("not written") && !log.to_lowercase().contains("warning"),
        "{log}"
    );
    // A vertex shader writing other names links with a warning only: what the stable
    // names prevent.
    let renamed = vertex.replace("phong_normal", "v_normal");
    let (_, bad_log) = link(&ctx, &renamed, &fragment);
    assert!(bad_log.contains("phong_normal"), "Mesa's log: {bad_log:?}");

    let gl = &ctx.gl;
    // SAFETY: the context is current on this thread; every object is its own, and the
    // slices match the sizes given to GL.
    let pixels = unsafe {
        gl.use_program(Some(program));
        // The host helpers' bytes, bound by the stable block names.
        let blocks: Vec<(&str, u32, Vec<u8>)> = light_bindings(&features, Stage::Fragment, &lights)
            .into_iter()
            .chain([
                material_binding(&scene.material),
                transform_binding(glam::Mat4::IDENTITY),
            ])
            .map(|b| (b.block, b.binding, b.bytes))
            .collect();
        for (name, binding, bytes) in &blocks {
            let index = gl
                .get_uniform_block_index(program, name)
                .unwrap_or_else(|| panic!("no block {name}"));
            gl.uniform_block_binding(program, index, *binding);
            let buffer = gl.create_buffer().unwrap();
            gl.bind_buffer(glow::UNIFORM_BUFFER, Some(buffer));
            gl.buffer_data_u8_slice(glow::UNIFORM_BUFFER, bytes, glow::STATIC_DRAW);
            gl.bind_buffer_base(glow::UNIFORM_BUFFER, *binding, Some(buffer));
        }
        // A quad over the viewport in the z = 0 plane, facing +z.
        let corners = [
            [-1.0f32, -1.0],
            [1.0, -1.0],
            [1.0, 1.0],
            [-1.0, -1.0],
            [1.0, 1.0],
            [-1.0, 1.0],
        ];
        let vertices: Vec<f32> = corners
            .iter()
            .flat_map(|c| [c[0], c[1], 0.0, 0.0, 0.0, 1.0])
            .collect();
        let vao = gl.create_vertex_array().unwrap();
        gl.bind_vertex_array(Some(vao));
        let vbo = gl.create_buffer().unwrap();
        gl.bind_buffer(glow::ARRAY_BUFFER, Some(vbo));
        gl.buffer_data_u8_slice(
            glow::ARRAY_BUFFER,
            bytemuck::cast_slice(&vertices),
            glow::STATIC_DRAW,
        );
        for (location, offset) in [(0, 0), (1, 12)] {
            gl.enable_vertex_attrib_array(location);
            gl.vertex_attrib_pointer_f32(location, 3, glow::FLOAT, false, 24, offset);
        }
        let size = SIZE as usize;
        let target = ctx.rgba32f_texture(size, size, None).unwrap();
        ctx.framebuffer(&[target]).unwrap();
        gl.viewport(0, 0, SIZE, SIZE);
        gl.draw_arrays(glow::TRIANGLES, 0, 6);
        let pixels = ctx.read_rgba32f(0, size, size).unwrap();
        ctx.check("the draw").unwrap();
        pixels
    };
    let mut worst = 0f32;
    for j in 0..SIZE {
        for i in 0..SIZE {
            let at = |k: i32| (k as f32 + 0.5) / SIZE as f32 * 2.0 - 1.0;
            let f = Fragment {
                position: vec3(at(i), at(j), 0.0),
                normal: Vec3::Z,
                material: scene.material,
            };
            let want = reference::f32::shade(&lights, &f);
            let p = ((j * SIZE + i) * 4) as usize;
            let got = Vec3::from_slice(&pixels[p..p + 3]);
            worst = worst.max((got - want).abs().max_element());
        }
    }
    // Interpolated positions differ from the pixel centres by rounding only.
    assert!(worst < 1e-4, "largest difference to the reference {worst}");
    assert!(pixels.iter().any(|&v| v > 0.05), "a lit picture");
}
