//! The render pipeline of `phongkit render`: the render stage of the scene's specialised
//! scene shader (`wgsl/render.wgsl` after the generated `phong_shade_scene`), a
//! full-screen triangle whose fragment shader ray-casts and shades every pixel into an
//! `Rgba32Float` target, read back as linear colours.

use std::borrow::Cow;

use crate::gpu::scene_buffers;
use crate::gpu::{Gpu, GpuError, read_texture};
use crate::render::{Camera, Image};
use phongkit::export::{self, Exported, Target};
use phongkit::layout::GpuRenderObject;
use phongkit::scene::Scene;
use phongkit::specialise::{SceneFeatures, Stage};
use phongkit::variant::Variant;

const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;

/// The features the render shader of `scene` is specialised on: its lights, whether any
/// object is specular, `variant`'s library.
pub fn render_features(scene: &Scene, variant: Variant) -> SceneFeatures {
    let specular = scene
        .objects
        .iter()
        .any(|o| o.material.specular != glam::Vec3::ZERO);
    SceneFeatures {
        variant,
        ..SceneFeatures::of_lights(&scene.lights, specular)
    }
}

/// `items` as the bytes of a storage buffer, which may not be empty: an unused zero
/// element stands in for none (the shader reads only `count` of them).
fn storage_bytes<T: bytemuck::Pod + Default>(items: Vec<T>) -> Vec<u8> {
    let items = if items.is_empty() {
        vec![T::default()]
    } else {
        items
    };
    bytemuck::cast_slice(&items).to_vec()
}

/// Renders `scene` as seen by `camera` with the scene shader of `variant`'s library on
/// `gpu`. A scene with more lights than a uniform array holds fails with the
/// export's message, which names the limit.
///
/// ```
/// use phongkit::scene::file;
/// use phongkit::variant::Variant;
/// use phongkit_conform::gpu::Gpu;
/// use phongkit_conform::render::{Camera, gpu, raycast};
///
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/scenes/four-lights.json");
/// let scene = file::read(path).unwrap();
/// let camera = Camera::new(&scene, 64, 48).unwrap();
/// let gpu_device = Gpu::lavapipe().unwrap(); // or Gpu::from_device(&device, &queue)
/// let image = gpu::render(&gpu_device, &scene, &camera, Variant::Precise).unwrap();
/// // Against the reference's ray caster on the CPU: the same rays, the same colours but
/// // for rounding (a silhouette pixel may flip between hit and miss).
/// let d = image.diff(&raycast::render(&scene, &camera, Variant::Precise));
/// assert_eq!(image.pixels.len(), 64 * 48);
/// assert!(d.differing_pixels * 100 <= image.pixels.len(), "{} pixels differ", d.differing_pixels);
/// ```
pub fn render(
    gpu: &Gpu,
    scene: &Scene,
    camera: &Camera,
    variant: Variant,
) -> Result<Image, GpuError> {
    let device = &gpu.device;
    let max_side = gpu.limits.max_texture_dimension_2d;
    if camera.width > max_side || camera.height > max_side {
        return Err(GpuError::Limit(format!(
            "{}x{} exceeds max_texture_dimension_2d = {max_side}",
            camera.width, camera.height
        )));
    }
    let objects = storage_bytes(scene.objects.iter().map(GpuRenderObject::from).collect());
    let max_binding = gpu.limits.max_storage_buffer_binding_size;
    if objects.len() as u64 > max_binding {
        return Err(GpuError::Limit(format!(
            "{} objects need {} bytes, more than max_storage_buffer_binding_size = {max_binding}",
            scene.objects.len(),
            objects.len()
        )));
    }
    let features = render_features(scene, variant);
    let shader_error = |message: String| GpuError::Shader {
        backend: "render",
        message,
    };
    let wgsl = match export::scene_shader(&features, Target::Wgsl, Stage::Render) {
        Ok(Exported::Text(text)) => text,
        Ok(Exported::Spirv(_)) => return Err(shader_error("WGSL came back binary".into())),
        Err(export::ExportError::Unsupported(m)) => return Err(GpuError::Limit(m)),
        Err(e) => return Err(e.into()),
    };
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("render"),
        source: wgpu::ShaderSource::Wgsl(Cow::Owned(wgsl)),
    });
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("render"),
        layout: None,
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("render_vertex_main"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("render_fragment_main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: FORMAT,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    });
    if let Some(e) = pollster::block_on(scope.pop()) {
        return Err(GpuError::Shader {
            backend: "render",
            message: e.to_string(),
        });
    }

    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let uniform = wgpu::BufferUsages::UNIFORM;
    let mut buffers = scene_buffers(gpu, &features, Stage::Render, &scene.lights);
    buffers.push((
        9,
        gpu.buffer_with(
            "render params",
            bytemuck::bytes_of(&camera.params(scene)),
            uniform,
        ),
    ));
    buffers.push((
        10,
        gpu.buffer_with("objects", &objects, wgpu::BufferUsages::STORAGE),
    ));
    let entries: Vec<wgpu::BindGroupEntry> = buffers
        .iter()
        .map(|(binding, b)| wgpu::BindGroupEntry {
            binding: *binding,
            resource: b.as_entire_binding(),
        })
        .collect();
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("render"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &entries,
    });
    let size = wgpu::Extent3d {
        width: camera.width,
        height: camera.height,
        depth_or_array_layers: 1,
    };
    let target = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("render target"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = target.create_view(&wgpu::TextureViewDescriptor::default());
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("render"),
    });
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("render"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
    gpu.queue.submit([encoder.finish()]);
    if let Some(e) = pollster::block_on(scope.pop()) {
        return Err(GpuError::Run(e.to_string()));
    }
    let bytes = read_texture(device, &gpu.queue, &target)?;
    gpu.take_uncaptured()?;
    let floats: Vec<f32> = bytemuck::pod_collect_to_vec(&bytes);
    let pixels = floats
        .chunks_exact(4)
        .map(|p| glam::Vec3::new(p[0], p[1], p[2]))
        .collect();
    Ok(Image {
        width: camera.width,
        height: camera.height,
        pixels,
    })
}
