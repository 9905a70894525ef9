//! The `gl` conformance backend: the conformance kernel's GLSL twin
//! (`src/gpu/conformance.comp`) with the committed `glsl/phong-450.glsl` pasted where it
//! `#include`s it, compiled by Mesa's GLSL compiler in an OpenGL 4.5 core context and run
//! on the same packed cases as the Vulkan backends.

use glow::HasContext;

use super::{Api, Context, GlError, include_text};
use crate::shaders::{CONFORMANCE_GLSL, WORKGROUP_SIZE};
use phongkit::layout::{Batch, GpuCase, GpuResult};

/// The OpenGL source of the kernel: the Vulkan GLSL harness with `include` pasted in
/// place of its `#include` (OpenGL has no `#include` without an extension) and without
/// the Vulkan-only `set = 0` qualifiers.
pub fn kernel_source(include: &str) -> String {
    CONFORMANCE_GLSL
        .replace(
            "#extension GL_GOOGLE_include_directive : require\n#include \"phong-450.glsl\"\n",
            include,
        )
        .replace("set = 0, ", "")
}

/// The kernel compiled on an OpenGL 4.5 core context, with its buffers.
pub struct ComputeRunner {
    ctx: Context,
    program: glow::Program,
    /// params (uniform 0); cases, directional, point, spot lights, results (storage 1-5).
    buffers: [glow::Buffer; 6],
    max_cases: usize,
}

impl ComputeRunner {
    /// Compiles the kernel with the committed include.
    pub fn new() -> Result<ComputeRunner, GlError> {
        ComputeRunner::with_include(include_text("450").expect("the 450 include is committed"))
    }

    /// Compiles the kernel with `include` in place of `glsl/phong-450.glsl` (an edited
    /// copy, say, to show that the verdict catches it).
    pub fn with_include(include: &str) -> Result<ComputeRunner, GlError> {
        let ctx = Context::new(Api::Core45)?;
        let shader = ctx.shader(glow::COMPUTE_SHADER, &kernel_source(include))?;
        let (program, _) = ctx.program(&[shader])?;
        let gl = &ctx.gl;
        // SAFETY: the context is current on this thread.
        let (buffers, max_cases) = unsafe {
            let mut buffers = Vec::new();
            for _ in 0..6 {
                buffers.push(gl.create_buffer().map_err(GlError::Run)?);
            }
            let groups = gl.get_parameter_indexed_i32(glow::MAX_COMPUTE_WORK_GROUP_COUNT, 0);
            let block = gl.get_parameter_i64(glow::MAX_SHADER_STORAGE_BLOCK_SIZE);
            let by_groups = groups.max(0) as usize * WORKGROUP_SIZE as usize;
            let by_block = block.max(0) as usize / std::mem::size_of::<GpuCase>();
            (buffers, by_groups.min(by_block))
        };
        ctx.check("creating the kernel's buffers")?;
        Ok(ComputeRunner {
            ctx,
            program,
            buffers: buffers.try_into().expect("six buffers"),
            max_cases,
        })
    }

    /// The renderer and GL version.
    pub fn describe(&self) -> String {
        self.ctx.describe()
    }

    /// The most cases one batch may hold (work-group count and storage block size).
    pub fn max_cases(&self) -> usize {
        self.max_cases
    }

    /// Shades every case of `batch`.
    pub fn run(&self, batch: &Batch) -> Result<Vec<GpuResult>, GlError> {
        let n = batch.cases.len();
        if n == 0 {
            return Ok(Vec::new());
        }
        if n > self.max_cases {
            return Err(GlError::Run(format!(
                "{n} cases in one batch, this context takes at most {}",
                self.max_cases
            )));
        }
        self.ctx.make_current()?;
        let gl = &self.ctx.gl;
        let [params, cases, directional, point, spot, results] = self.buffers;
        let result_bytes = n * std::mem::size_of::<GpuResult>();
        // SAFETY: the context is current on this thread; every buffer is one of its own,
        // and the read-back slice is exactly the results buffer's size.
        unsafe {
            gl.use_program(Some(self.program));
            gl.bind_buffer(glow::UNIFORM_BUFFER, Some(params));
            gl.buffer_data_u8_slice(
                glow::UNIFORM_BUFFER,
                bytemuck::cast_slice(&[n as u32, 0, 0, 0]),
                glow::STREAM_DRAW,
            );
            gl.bind_buffer_base(glow::UNIFORM_BUFFER, 0, Some(params));
            let inputs: [(glow::Buffer, &[u8]); 4] = [
                (cases, bytemuck::cast_slice(&batch.cases)),
                (directional, bytemuck::cast_slice(&batch.directional)),
                (point, bytemuck::cast_slice(&batch.point)),
                (spot, bytemuck::cast_slice(&batch.spot)),
            ];
            for (binding, (buffer, bytes)) in (1..).zip(inputs) {
                gl.bind_buffer(glow::SHADER_STORAGE_BUFFER, Some(buffer));
                if bytes.is_empty() {
                    // An empty array is never read; the binding still needs storage.
                    gl.buffer_data_size(glow::SHADER_STORAGE_BUFFER, 16, glow::STREAM_DRAW);
                } else {
                    gl.buffer_data_u8_slice(glow::SHADER_STORAGE_BUFFER, bytes, glow::STREAM_DRAW);
                }
                gl.bind_buffer_base(glow::SHADER_STORAGE_BUFFER, binding, Some(buffer));
            }
            gl.bind_buffer(glow::SHADER_STORAGE_BUFFER, Some(results));
            gl.buffer_data_size(
                glow::SHADER_STORAGE_BUFFER,
                result_bytes as i32,
                glow::STREAM_READ,
            );
            gl.bind_buffer_base(glow::SHADER_STORAGE_BUFFER, 5, Some(results));
            gl.dispatch_compute((n as u32).div_ceil(WORKGROUP_SIZE), 1, 1);
            gl.memory_barrier(glow::BUFFER_UPDATE_BARRIER_BIT);
            let mut out = vec![GpuResult::default(); n];
            gl.get_buffer_sub_data(
                glow::SHADER_STORAGE_BUFFER,
                0,
                bytemuck::cast_slice_mut(&mut out),
            );
            self.ctx.check("the conformance dispatch")?;
            Ok(out)
        }
    }
}

impl Drop for ComputeRunner {
    fn drop(&mut self) {
        if self.ctx.make_current().is_err() {
            return;
        }
        // SAFETY: the context is current; these objects are its own.
        unsafe {
            for b in self.buffers {
                self.ctx.gl.delete_buffer(b);
            }
            self.ctx.gl.delete_program(self.program);
        }
    }
}
