// phongkit's WebGPU code for the conformance kernel (conform/src/browser/webgpu.js): the
// browser backend's page (page.js) and the live demo's "check this browser" button
// (`phongkit export --demo` copies this file next to web/demo/index.html) run the same
// functions. The batch layout is phongkit::layout::Batch's, the kernel's bindings are
// those of conform/src/shaders/conformance.wgsl.

const WORKGROUP_SIZE = 64;
const RESULT_BYTES = 32; // phongkit::layout::GpuResult: two vec4f

export const message = (e) => String((e && e.message) || e);

// The adapter's device with its largest buffer limits, and what the adapter says about
// itself; `onEvent(text)` hears of a lost device and of uncaptured errors.
export async function open(onEvent) {
  if (!navigator.gpu) {
    throw new Error('navigator.gpu is missing (WebGPU is off: is --enable-unsafe-webgpu set, and is the page a secure context?)');
  }
  const adapter = await navigator.gpu.requestAdapter();
  if (!adapter) throw new Error('navigator.gpu.requestAdapter() returned no adapter');
  const wanted = ['maxStorageBufferBindingSize', 'maxBufferSize', 'maxComputeWorkgroupsPerDimension'];
  const requiredLimits = Object.fromEntries(wanted.map((k) => [k, adapter.limits[k]]));
  const device = await adapter.requestDevice({ requiredLimits });
  device.lost.then((info) => onEvent(`the WebGPU device was lost (${info.reason}): ${info.message}`));
  device.addEventListener('uncapturederror', (e) => onEvent(`uncaptured WebGPU error: ${e.error.message}`));
  const info = adapter.info || {};
  // The user agent string names only the major version; the high-entropy hints the rest.
  const brands = navigator.userAgentData
    ? (await navigator.userAgentData.getHighEntropyValues(['fullVersionList'])).fullVersionList || []
    : [];
  const chromium = brands.find((b) => /Chrom/.test(b.brand));
  const hello = {
    browserVersion: chromium ? `${chromium.brand} ${chromium.version}` : '',
    adapter: { vendor: info.vendor || '', architecture: info.architecture || '', device: info.device || '', description: info.description || '' },
    features: [...adapter.features].sort(),
    limits: {
      maxStorageBufferBindingSize: device.limits.maxStorageBufferBindingSize,
      maxComputeWorkgroupsPerDimension: device.limits.maxComputeWorkgroupsPerDimension,
    },
    userAgent: navigator.userAgent,
  };
  return { device, hello };
}

// phongkit's vertex layout for the scene shaders' vertex stage: position, normal.
const VERTEX_BUFFERS = [{
  arrayStride: 24,
  attributes: [
    { shaderLocation: 0, offset: 0, format: 'float32x3' },
    { shaderLocation: 1, offset: 12, format: 'float32x3' },
  ],
}];

async function messagesOf(module) {
  const info = await module.getCompilationInfo();
  return info.messages.map((m) => ({ type: m.type, line: m.lineNum, column: m.linePos, message: m.message }));
}

// createShaderModule, getCompilationInfo, and each pipeline the job asks for.
export async function compile(device, job, kernels) {
  const errors = [];
  device.pushErrorScope('validation');
  const module = device.createShaderModule({ code: job.code, label: job.name });
  const messages = await messagesOf(module);
  for (const p of job.pipelines) {
    try {
      if (p.kind === 'compute') {
        const pipeline = await device.createComputePipelineAsync({
          label: `${job.name}: ${p.entry}`,
          layout: 'auto',
          compute: { module, entryPoint: p.entry, constants: p.constants },
        });
        if (job.kernel !== null) kernels.set(job.kernel, pipeline);
      } else {
        let vertexModule = module;
        if (p.vertexCode !== null) {
          vertexModule = device.createShaderModule({ code: p.vertexCode, label: `${job.name} (vertex)` });
          messages.push(...(await messagesOf(vertexModule)));
        }
        await device.createRenderPipelineAsync({
          label: `${job.name}: ${p.vertex} + ${p.fragment}`,
          layout: 'auto',
          vertex: { module: vertexModule, entryPoint: p.vertex, buffers: p.vertexInputs ? VERTEX_BUFFERS : [] },
          fragment: { module, entryPoint: p.fragment, constants: p.constants, targets: [{ format: 'rgba16float' }] },
        });
      }
    } catch (e) {
      errors.push(`${p.entry || p.fragment}: ${message(e)}`);
    }
  }
  const scope = await device.popErrorScope();
  if (scope) errors.push(scope.message);
  return JSON.stringify({ messages, errors });
}

// The conformance kernel `pipeline` on `n` cases: `data` holds the batch's four arrays
// (cases, directional, point and spot lights: phongkit::layout::Batch), `sizes` their
// byte lengths. Resolves to the results' bytes (phongkit::layout::GpuResult per case).
// The buffers of each device, by role, kept from batch to batch (grown when a batch needs
// more): a new buffer per batch cost a zero-fill and an allocation in the GPU process.
const pools = new WeakMap();

function pooled(device, role, size, usage) {
  if (!pools.has(device)) pools.set(device, new Map());
  const pool = pools.get(device);
  const need = Math.max(256, Math.ceil(size / 256) * 256);
  const old = pool.get(role);
  if (old && old.size >= need) return old;
  if (old) old.destroy();
  const b = device.createBuffer({ size: Math.max(need, old ? old.size * 2 : 0), usage, label: role });
  pool.set(role, b);
  return b;
}

export async function runKernel(device, pipeline, data, sizes, n) {
  const storage = GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_DST;
  const params = pooled(device, 'params', 16, GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST);
  device.queue.writeBuffer(params, 0, new Uint32Array([n, 0, 0, 0]));
  let offset = 0;
  const inputs = sizes.map((size, k) => {
    const b = pooled(device, `input ${k}`, size, storage);
    if (size > 0) device.queue.writeBuffer(b, 0, data, offset, size);
    offset += size;
    return b;
  });
  const bytes = n * RESULT_BYTES;
  const results = pooled(device, 'results', bytes, GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC);
  const readback = pooled(device, 'readback', bytes, GPUBufferUsage.MAP_READ | GPUBufferUsage.COPY_DST);
  device.pushErrorScope('validation');
  const bindGroup = device.createBindGroup({
    layout: pipeline.getBindGroupLayout(0),
    entries: [params, ...inputs, results].map((b, binding) => ({ binding, resource: { buffer: b } })),
  });
  const encoder = device.createCommandEncoder();
  const pass = encoder.beginComputePass();
  pass.setPipeline(pipeline);
  pass.setBindGroup(0, bindGroup);
  pass.dispatchWorkgroups(Math.ceil(n / WORKGROUP_SIZE));
  pass.end();
  encoder.copyBufferToBuffer(results, 0, readback, 0, bytes);
  device.queue.submit([encoder.finish()]);
  const scope = await device.popErrorScope();
  if (scope) throw new Error(scope.message);
  await readback.mapAsync(GPUMapMode.READ, 0, bytes);
  const out = readback.getMappedRange(0, bytes).slice(0);
  readback.unmap();
  return out;
}
