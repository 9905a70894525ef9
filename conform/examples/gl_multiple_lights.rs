//! A classic OpenGL "multiple lights" fragment shader, of the kind GL tutorials teach, on
//! the committed GLSL 330 include: one directional, one point and one spot light; the
//! material from a diffuse map and a specular map per fragment. Written for phongkit (no
//! tutorial code), compiled by Mesa's own GLSL compiler through raw OpenGL (EGL, no
//! window), drawn on a quad and checked against the Rust reference pixel by pixel.
//!
//! Porting from a tutorial shader, two things differ:
//! - per-light ambient: tutorials give each light an ambient colour; phongkit has one
//!   `phong_ambient(ambient_light, m)`, so pass the sum of the lights' ambient colours
//!   (k_a * sum(i_a) is the same term);
//! - the N.L gate: phongkit's specular is 0 where N.L <= 0 (the light is behind the
//!   surface); tutorial shaders usually compute `pow(max(dot(reflect(-l, n), v), 0), s)`
//!   without it, so a surface lit from behind still shows a highlight. [`gate_study`]
//!   counts how often that changes an 8-bit colour.
//!
//! Run with `cargo run --example gl_multiple_lights --features gpu [out.png]`.

use glam::{Vec2, Vec3, vec3};
use glow::HasContext;
use phongkit::scene::{DirectionalLight, Fragment, Lights, Material, PointLight, SpotLight};
use phongkit_conform::gl::{Api, Context};

/// The picture's size, and the maps' (one texel per pixel).
pub const SIZE: i32 = 96;

/// The fragment shader: the include is pasted after `#version 330 core`.
const FRAGMENT: &str = "
in vec3 world_position;
in vec3 normal;
in vec2 uv;
out vec4 frag_color;

uniform vec3 view_position;
uniform vec3 ambient_light;   // the sum of the lights' ambient colours
uniform PhongDirectionalLight sun;
uniform PhongPointLight lamp;
uniform PhongSpotLight torch;
uniform sampler2D diffuse_map;
uniform sampler2D specular_map;
uniform float shininess;

void main() {
    vec3 kd = texture(diffuse_map, uv).rgb;
    PhongMaterial m = PhongMaterial(kd, kd, texture(specular_map, uv).rgb, shininess);
    vec3 view_dir = view_position - world_position;
    vec3 color = phong_ambient(ambient_light, m);
    color += phong_directional(sun, m, normal, view_dir);
    color += phong_point(lamp, m, world_position, normal, view_dir);
    color += phong_spot(torch, m, world_position, normal, view_dir);
    frag_color = vec4(phong_saturate(color), 1.0);
}
";

/// A quad over the viewport in the z = 0 plane, facing +z, with texture coordinates.
const VERTEX: &str = "#version 330 core
layout(location = 0) in vec2 corner;
out vec3 world_position;
out vec3 normal;
out vec2 uv;
void main() {
    world_position = vec3(corner, 0.0);
    normal = vec3(0.0, 0.0, 1.0);
    uv = corner * 0.5 + 0.5;
    gl_Position = vec4(corner, 0.0, 1.0);
}
";

/// The scene: its lights, shininess and camera.
pub fn lights() -> Lights {
    Lights {
        ambient_light: Vec3::splat(0.05 * 3.0), // three lights with 0.05 ambient each
        camera: vec3(0.0, 0.0, 2.0),
        directional: vec![DirectionalLight {
            direction: vec3(-0.2, -1.0, -0.3),
            color: Vec3::splat(0.4),
            specular: Vec3::splat(0.5),
        }],
        point: vec![PointLight {
            position: vec3(0.6, 0.5, 0.6),
            color: vec3(0.8, 0.6, 0.4),
            specular: Vec3::ONE,
            attenuation: vec3(1.0, 0.09, 0.032),
        }],
        spot: vec![SpotLight {
            position: vec3(-0.4, -0.3, 1.0),
            direction: vec3(0.2, 0.1, -1.0),
            color: Vec3::ONE,
            specular: Vec3::ONE,
            attenuation: vec3(1.0, 0.09, 0.032),
            cos_inner: 12.5f32.to_radians().cos(),
            cos_outer: 17.5f32.to_radians().cos(),
        }],
    }
}

/// Shininess of the material.
pub const SHININESS: f32 = 32.0;

/// The diffuse and specular maps: RGBA8 texels, `SIZE` x `SIZE` (a wooden-looking
/// gradient with darker rings; a steel rim that is shiny, wood that is not).
pub fn maps() -> (Vec<u8>, Vec<u8>) {
    let mut diffuse = Vec::new();
    let mut specular = Vec::new();
    for j in 0..SIZE {
        for i in 0..SIZE {
            let p = Vec2::new(i as f32, j as f32) / SIZE as f32 - 0.5;
            let rim = p.x.abs().max(p.y.abs()) > 0.42;
            let ring = ((p.length() * 40.0).sin() * 0.5 + 0.5) * 0.3;
            let wood = [
                (0.55 - ring) * 255.0,
                (0.35 - ring * 0.6) * 255.0,
                0.15 * 255.0,
            ];
            let (d, s) = if rim {
                ([140.0, 140.0, 150.0], [230.0, 230.0, 230.0])
            } else {
                (wood, [20.0, 20.0, 20.0])
            };
            diffuse.extend(
                d.map(|c: f32| c.round().clamp(0.0, 255.0) as u8)
                    .into_iter()
                    .chain([255]),
            );
            specular.extend(s.map(|c: f32| c as u8).into_iter().chain([255]));
        }
    }
    (diffuse, specular)
}

/// The fragment of pixel (i, j): its position on the quad, the normal, the maps' texel.
pub fn fragment(i: i32, j: i32, diffuse: &[u8], specular: &[u8]) -> Fragment {
    let at = |k: i32| (k as f32 + 0.5) / SIZE as f32 * 2.0 - 1.0;
    let t = ((j * SIZE + i) * 4) as usize;
    let texel = |m: &[u8]| Vec3::new(m[t] as f32, m[t + 1] as f32, m[t + 2] as f32) / 255.0;
    let kd = texel(diffuse);
    Fragment {
        position: vec3(at(i), at(j), 0.0),
        normal: Vec3::Z,
        material: Material {
            ambient: kd,
            diffuse: kd,
            specular: texel(specular),
            shininess: SHININESS,
        },
    }
}

/// Renders the quad on Mesa's OpenGL 3.3 core and returns RGBA32F pixels, row 0 at the
/// bottom.
pub fn render() -> Result<Vec<f32>, String> {
    let ctx = Context::new(Api::Core33).map_err(|e| e.to_string())?;
    let include = phongkit_conform::gl::include_text("330").expect("committed");
    let err = |e: phongkit_conform::gl::GlError| e.to_string();
    let vertex = ctx.shader(glow::VERTEX_SHADER, VERTEX).map_err(err)?;
    let fragment = ctx
        .shader(
            glow::FRAGMENT_SHADER,
            &format!("#version 330 core\n{include}{FRAGMENT}"),
        )
        .map_err(err)?;
    let (program, _) = ctx.program(&[vertex, fragment]).map_err(err)?;
    let l = lights();
    let (diffuse, specular) = maps();
    let gl = &ctx.gl;
    // SAFETY: the context is current on this thread; every object is its own and every
    // slice matches the size given to GL.
    unsafe {
        gl.use_program(Some(program));
        let set3 = |name: &str, v: Vec3| {
            let loc = gl.get_uniform_location(program, name);
            gl.uniform_3_f32(loc.as_ref(), v.x, v.y, v.z);
        };
        let set1 = |name: &str, v: f32| {
            let loc = gl.get_uniform_location(program, name);
            gl.uniform_1_f32(loc.as_ref(), v);
        };
        set3("view_position", l.camera);
        set3("ambient_light", l.ambient_light);
        let (sun, lamp, torch) = (&l.directional[0], &l.point[0], &l.spot[0]);
        set3("sun.direction", sun.direction);
        set3("sun.color", sun.color);
        set3("sun.specular", sun.specular);
        set3("lamp.position", lamp.position);
        set3("lamp.color", lamp.color);
        set3("lamp.specular", lamp.specular);
        set3("lamp.attenuation", lamp.attenuation);
        set3("torch.position", torch.position);
        set3("torch.direction", torch.direction);
        set3("torch.color", torch.color);
        set3("torch.specular", torch.specular);
        set3("torch.attenuation", torch.attenuation);
        set1("torch.cos_inner", torch.cos_inner);
        set1("torch.cos_outer", torch.cos_outer);
        set1("shininess", SHININESS);
        for (unit, (name, texels)) in [("diffuse_map", &diffuse), ("specular_map", &specular)]
            .into_iter()
            .enumerate()
        {
            let t = gl.create_texture()?;
            gl.active_texture(glow::TEXTURE0 + unit as u32);
            gl.bind_texture(glow::TEXTURE_2D, Some(t));
            gl.tex_parameter_i32(
                glow::TEXTURE_2D,
                glow::TEXTURE_MIN_FILTER,
                glow::NEAREST as i32,
            );
            gl.tex_parameter_i32(
                glow::TEXTURE_2D,
                glow::TEXTURE_MAG_FILTER,
                glow::NEAREST as i32,
            );
            gl.tex_image_2d(
                glow::TEXTURE_2D,
                0,
                glow::RGBA8 as i32,
                SIZE,
                SIZE,
                0,
                glow::RGBA,
                glow::UNSIGNED_BYTE,
                glow::PixelUnpackData::Slice(Some(texels)),
            );
            let loc = gl.get_uniform_location(program, name);
            gl.uniform_1_i32(loc.as_ref(), unit as i32);
        }
        let corners: [f32; 12] = [
            -1.0, -1.0, 1.0, -1.0, 1.0, 1.0, -1.0, -1.0, 1.0, 1.0, -1.0, 1.0,
        ];
        let vao = gl.create_vertex_array()?;
        gl.bind_vertex_array(Some(vao));
        let vbo = gl.create_buffer()?;
        gl.bind_buffer(glow::ARRAY_BUFFER, Some(vbo));
        gl.buffer_data_u8_slice(
            glow::ARRAY_BUFFER,
            bytemuck::cast_slice(&corners),
            glow::STATIC_DRAW,
        );
        gl.enable_vertex_attrib_array(0);
        gl.vertex_attrib_pointer_f32(0, 2, glow::FLOAT, false, 8, 0);
        let size = SIZE as usize;
        gl.active_texture(glow::TEXTURE2);
        let target = ctx.rgba32f_texture(size, size, None).map_err(err)?;
        ctx.framebuffer(&[target]).map_err(err)?;
        gl.viewport(0, 0, SIZE, SIZE);
        gl.draw_arrays(glow::TRIANGLES, 0, 6);
        let pixels = ctx.read_rgba32f(0, size, size).map_err(err)?;
        ctx.check("drawing").map_err(err)?;
        Ok(pixels)
    }
}

/// How often a tutorial-style specular without the N.L gate changes an 8-bit colour:
/// `n` random fragments (normal, position, view and material random; the three lights
/// of [`lights`] moved at random), shaded by the f32 reference and by the reference with
/// the specular of every light whose N.L <= 0 added as a tutorial shader adds it.
/// Returns the fraction of fragments with a channel one 8-bit step or more apart.
pub fn gate_study(n: u64) -> f64 {
    use phongkit::reference::f32 as r;
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 40) as f32 / (1u64 << 24) as f32
    };
    let unit = |next: &mut dyn FnMut() -> f32| {
        let v = vec3(next() * 2.0 - 1.0, next() * 2.0 - 1.0, next() * 2.0 - 1.0);
        if v.length() < 1e-3 {
            Vec3::Z
        } else {
            v.normalize()
        }
    };
    let mut differ = 0;
    for _ in 0..n {
        let mut l = lights();
        l.directional[0].direction = unit(&mut next);
        l.point[0].position = unit(&mut next) * 2.0;
        l.spot[0].position = unit(&mut next) * 2.0;
        l.spot[0].direction = -l.spot[0].position + unit(&mut next) * 0.3;
        l.camera = unit(&mut next) * 3.0;
        let f = Fragment {
            position: Vec3::ZERO,
            normal: unit(&mut next),
            material: Material {
                ambient: Vec3::splat(next()),
                diffuse: Vec3::splat(next()),
                specular: Vec3::splat(next()),
                shininess: 2.0 + next() * 126.0,
            },
        };
        let gated = r::shade(&l, &f);
        // The tutorial form: reflect(-l, n) and the highlight whatever N.L is.
        let n_ = r::safe_normalize(f.normal);
        let v = r::safe_normalize(l.camera - f.position);
        let mut extra = Vec3::ZERO;
        let mut add = |to_light: Vec3, specular: Vec3, factor: f32| {
            let ld = r::safe_normalize(to_light);
            if n_.dot(ld) <= 0.0 {
                let reflected = 2.0 * n_.dot(ld) * n_ - ld;
                let s = reflected.dot(v).max(0.0).powf(f.material.shininess);
                extra += factor * f.material.specular * specular * s;
            }
        };
        add(-l.directional[0].direction, l.directional[0].specular, 1.0);
        let p = &l.point[0];
        add(
            p.position - f.position,
            p.specular,
            r::attenuation((p.position - f.position).length(), p.attenuation),
        );
        let s = &l.spot[0];
        let to = s.position - f.position;
        add(
            to,
            s.specular,
            r::spot_factor(s, r::safe_normalize(to)) * r::attenuation(to.length(), s.attenuation),
        );
        let tutorial = r::saturate(r::shade_unclamped(&l, &f) + extra);
        let step = |c: Vec3| (c * 255.0).round();
        if (step(gated) - step(tutorial)).abs().max_element() >= 1.0 {
            differ += 1;
        }
    }
    differ as f64 / n as f64
}

fn main() -> Result<(), String> {
    let pixels = render()?;
    let (diffuse, specular) = maps();
    let mut worst = 0f32;
    for j in 0..SIZE {
        for i in 0..SIZE {
            let want =
                phongkit::reference::f32::shade(&lights(), &fragment(i, j, &diffuse, &specular));
            let p = ((j * SIZE + i) * 4) as usize;
            worst = worst.max(
                (Vec3::from_slice(&pixels[p..p + 3]) - want)
                    .abs()
                    .max_element(),
            );
        }
    }
    println!("Mesa's OpenGL against the f32 reference: at most {worst:.2e} per channel");
    println!(
        "without the N.L gate, {:.1}% of 200,000 random fragments change by an 8-bit step",
        100.0 * gate_study(200_000)
    );
    if let Some(out) = std::env::args().nth(1) {
        let rgba: Vec<u8> = (0..SIZE)
            .rev()
            .flat_map(|j| (0..SIZE).map(move |i| (j, i)))
            .flat_map(|(j, i)| {
                let p = ((j * SIZE + i) * 4) as usize;
                pixels[p..p + 4]
                    .iter()
                    .map(|&c| (c * 255.0).round().clamp(0.0, 255.0) as u8)
                    .collect::<Vec<_>>()
            })
            .collect();
        phongkit_conform::render::image::write_png(
            std::path::Path::new(&out),
            SIZE as u32,
            SIZE as u32,
            &rgba,
        )
        .map_err(|e| e.to_string())?;
    }
    Ok(())
}
