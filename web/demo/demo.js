// phongkit's live demo (web/demo/demo.js). Everything it draws comes from phongkit's WGSL
// (assets/render-*.wgsl: the generic render shader of each variant) on the bind group the
// CPU packed (assets/SCENE.bin, field offsets in assets/SCENE.json); the sliders change
// floats in place. "check this browser" runs the browser backend's own code (webgpu.js).
// With `?test` the page tests itself and posts what it finds to /report/NAME
// (conform/tests/suite/web.rs serves it).
import { compile, message, open, runKernel } from './webgpu.js';
import { packScene, parseSceneFile } from './scene-file.js';

const VARIANTS = ['precise', 'stable', 'fast', 'blinn-phong', 'pow-int'];
const $ = (id) => document.getElementById(id);
const testing = new URLSearchParams(location.search).has('test');
const errors = [];

function showError(text) {
  errors.push(text);
  $('error').hidden = false;
  $('error').textContent += `${text}\n`;
}
window.addEventListener('error', (e) => showError(String(e.message)));
window.addEventListener('unhandledrejection', (e) => showError(message(e.reason)));
const consoleError = console.error;
console.error = (...args) => { showError(args.map(String).join(' ')); consoleError(...args); };

const report = (name, body, type = 'application/json') =>
  fetch(`/report/${name}`, { method: 'POST', body, headers: { 'content-type': type } });
const fetchOk = async (url) => {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: ${r.status} (run \`phongkit export --demo web/demo\` first)`);
  return r;
};

const state = { device: null, adapter: '', scene: null, bytes: null, floats: null, variant: 'precise', view: 'clamped', pipelines: new Map() };

// The render pipeline of a variant, clamped or unclamped; Tint's errors shown, not a blank canvas.
async function pipeline(variant, hdr) {
  const key = `${variant}${hdr ? '-hdr' : ''}`;
  if (!state.pipelines.has(key)) {
    const code = await (await fetchOk(`assets/render-${key}.wgsl`)).text();
    const module = state.device.createShaderModule({ code, label: `render-${key}.wgsl` });
    const info = await module.getCompilationInfo();
    const bad = info.messages.find((m) => m.type === 'error');
    if (bad) throw new Error(`the browser refused render-${key}.wgsl: ${bad.lineNum}:${bad.linePos}: ${bad.message}`);
    state.pipelines.set(key, await state.device.createRenderPipelineAsync({
      label: key,
      layout: 'auto',
      vertex: { module, entryPoint: 'render_vertex_main' },
      fragment: { module, entryPoint: 'render_fragment_main', targets: [{ format: 'rgba32float' }] },
    }));
  }
  return state.pipelines.get(key);
}

// The scene rendered with the current variant and view: RGBA f32 per pixel, rows top down.
async function renderPixels() {
  const device = state.device;
  const { width, height, bindings } = state.scene;
  const p = await pipeline(state.variant, state.view === 'overflow');
  const created = [];
  const entries = bindings.map((b) => {
    const usage = (b.kind === 'uniform' ? GPUBufferUsage.UNIFORM : GPUBufferUsage.STORAGE) | GPUBufferUsage.COPY_DST;
    const buffer = device.createBuffer({ size: Math.max(16, Math.ceil(b.size / 16) * 16), usage });
    created.push(buffer);
    device.queue.writeBuffer(buffer, 0, state.bytes, b.offset, b.size);
    return { binding: b.binding, resource: { buffer } };
  });
  device.pushErrorScope('validation');
  const bindGroup = device.createBindGroup({ layout: p.getBindGroupLayout(0), entries });
  const texture = device.createTexture({ size: [width, height], format: 'rgba32float', usage: GPUTextureUsage.RENDER_ATTACHMENT | GPUTextureUsage.COPY_SRC });
  const bytesPerRow = Math.ceil((width * 16) / 256) * 256;
  const readback = device.createBuffer({ size: bytesPerRow * height, usage: GPUBufferUsage.MAP_READ | GPUBufferUsage.COPY_DST });
  const encoder = device.createCommandEncoder();
  const pass = encoder.beginRenderPass({ colorAttachments: [{ view: texture.createView(), loadOp: 'clear', clearValue: [0, 0, 0, 1], storeOp: 'store' }] });
  pass.setPipeline(p);
  pass.setBindGroup(0, bindGroup);
  pass.draw(3);
  pass.end();
  encoder.copyTextureToBuffer({ texture }, { buffer: readback, bytesPerRow }, [width, height]);
  device.queue.submit([encoder.finish()]);
  const scope = await device.popErrorScope();
  if (scope) throw new Error(scope.message);
  await readback.mapAsync(GPUMapMode.READ);
  const padded = new Float32Array(readback.getMappedRange());
  const pixels = new Float32Array(width * height * 4);
  for (let y = 0; y < height; y++) {
    pixels.set(padded.subarray((y * bytesPerRow) / 4, (y * bytesPerRow) / 4 + width * 4), y * width * 4);
  }
  readback.unmap();
  for (const b of [...created, readback, texture]) b.destroy();
  return pixels;
}

// phongkit's 8-bit quantisation (conform/src/render/image.rs, to_8bit).
const to8 = (c) => Math.round(Math.min(Math.max(c, 0), 1) * 255);

function paint(pixels) {
  const { width, height } = state.scene;
  const canvas = $('picture');
  canvas.width = width;
  canvas.height = height;
  const image = new ImageData(width, height);
  for (let i = 0; i < width * height; i++) {
    const [r, g, b] = pixels.subarray(i * 4, i * 4 + 3);
    let rgb = [to8(r), to8(g), to8(b)];
    if (state.view === 'overflow') {
      // The lecture's overflow: channels above 1 would be clipped. Dim what fits, and
      // colour what overflows from red (just above 1) to yellow (16x and more).
      const m = Math.max(r, g, b);
      rgb = m > 1 ? [255, to8(Math.log2(m) / 4), 0] : rgb.map((c) => Math.round(c * 0.35));
    }
    image.data.set([...rgb, 255], i * 4);
  }
  canvas.getContext('2d').putImageData(image, 0, 0);
}

let pending = null;
function redraw() {
  if (pending) return pending;
  pending = new Promise((resolve) => requestAnimationFrame(resolve))
    .then(async () => {
      pending = null;
      const t = performance.now();
      const pixels = await renderPixels();
      paint(pixels);
      $('status').textContent = `${state.scene.name}, ${state.variant}, ${state.view}: ${(performance.now() - t).toFixed(1)} ms on ${state.adapter}`;
      return pixels;
    })
    .catch((e) => { pending = null; showError(message(e)); });
  return pending;
}

// The lights the sliders move: point lights, then spot lights.
function lights() {
  return [
    ...state.scene.points.map((l, i) => ({ name: `point light ${i + 1}`, ...l })),
    ...state.scene.spots.map((l, i) => ({ name: `spot light ${i + 1}`, ...l })),
  ];
}

const f32 = (offset) => state.floats[offset / 4];
const setF32 = (offset, value) => { state.floats[offset / 4] = value; };

function syncControls() {
  const ls = lights();
  $('light').replaceChildren(...ls.map((l, i) => new Option(l.name, i)));
  for (const id of ['light', 'light-x', 'light-y', 'light-z', 'attenuation']) $(id).disabled = ls.length === 0;
  const spot = state.scene.spots[0];
  for (const id of ['spot-outer', 'spot-inner']) $(id).disabled = !spot;
  if (spot) {
    $('spot-outer').value = (Math.acos(f32(spot.cos_outer)) * 180) / Math.PI;
    $('spot-inner').value = (Math.acos(f32(spot.cos_inner)) * 180) / Math.PI;
  }
  if (ls.length) {
    $('attenuation').value = f32(ls[0].attenuation + 8);
    syncLight();
  }
  const shininess = state.scene.objects.length ? f32(state.scene.objects[0].shininess) : 32;
  $('shininess').value = Math.log2(shininess);
  outputs();
}

function syncLight() {
  const l = lights()[Number($('light').value)];
  ['light-x', 'light-y', 'light-z'].forEach((id, k) => { $(id).value = f32(l.position + 4 * k); });
}

function outputs() {
  $('shininess-out').textContent = (2 ** Number($('shininess').value)).toFixed(1);
  $('attenuation-out').textContent = Number($('attenuation').value).toFixed(3);
  $('spot-outer-out').textContent = `${$('spot-outer').value} deg`;
  $('spot-inner-out').textContent = `${$('spot-inner').value} deg`;
}

function useScene(json, bytes) {
  state.scene = json;
  state.bytes = bytes;
  state.floats = new Float32Array(bytes);
  syncControls();
}

async function loadScene(name) {
  const json = await (await fetchOk(`assets/${name}.json`)).json();
  useScene(json, await (await fetchOk(`assets/${name}.bin`)).arrayBuffer());
}

// A scene file of the visitor's own; a bad one names its field here and keeps the scene.
function loadSceneText(text, name) {
  try {
    const { json, bytes } = packScene(parseSceneFile(text), name, 640, 480);
    $('drop-error').textContent = '';
    useScene(json, bytes);
    return true;
  } catch (e) {
    $('drop-error').textContent = `${name}: ${message(e)}`;
    return false;
  }
}

function wire() {
  $('scene').onchange = async () => { await loadScene($('scene').value); await redraw(); };
  $('variant').onchange = () => { state.variant = $('variant').value; redraw(); };
  for (const r of document.querySelectorAll('input[name=view]')) r.onchange = () => { state.view = r.value; redraw(); };
  $('light').onchange = syncLight;
  ['light-x', 'light-y', 'light-z'].forEach((id, k) => {
    $(id).oninput = () => { setF32(lights()[Number($('light').value)].position + 4 * k, Number($(id).value)); redraw(); };
  });
  $('shininess').oninput = () => {
    for (const o of state.scene.objects) setF32(o.shininess, 2 ** Number($('shininess').value));
    outputs(); redraw();
  };
  $('attenuation').oninput = () => {
    for (const l of lights()) setF32(l.attenuation + 8, Number($('attenuation').value));
    outputs(); redraw();
  };
  const spotAngle = (field, id) => () => {
    for (const s of state.scene.spots) setF32(s[field], Math.cos((Number($(id).value) * Math.PI) / 180));
    outputs(); redraw();
  };
  $('spot-outer').oninput = spotAngle('cos_outer', 'spot-outer');
  $('spot-inner').oninput = spotAngle('cos_inner', 'spot-inner');
  const dropped = async (file) => {
    if (file && loadSceneText(await file.text(), file.name)) await redraw();
  };
  $('file').onchange = () => dropped($('file').files[0]);
  $('drop').ondragover = (e) => e.preventDefault();
  $('drop').ondrop = (e) => { e.preventDefault(); dropped(e.dataTransfer.files[0]); };
  $('check').onclick = async () => {
    try { await check(); } catch (e) { showError(message(e)); }
  };
}

// N conformance cases on this GPU, judged by the intervals the CPU computed.
async function check() {
  $('check-result').textContent = 'running...';
  const meta = await (await fetchOk('assets/check.json')).json();
  const bin = await (await fetchOk('assets/check.bin')).arrayBuffer();
  const code = await (await fetchOk('assets/conformance.wgsl')).text();
  const kernels = new Map();
  const job = { name: 'the conformance kernel', code, pipelines: [{ kind: 'compute', entry: 'conformance_main', constants: {} }], kernel: 0 };
  const compiled = JSON.parse(await compile(state.device, job, kernels));
  const refused = [...compiled.messages.filter((m) => m.type === 'error').map((m) => m.message), ...compiled.errors];
  if (refused.length) throw new Error(`the browser refused the conformance kernel: ${refused[0]}`);
  const t = performance.now();
  const results = new Float32Array(await runKernel(state.device, kernels.get(0), bin, meta.sizes, meta.cases));
  const seconds = (performance.now() - t) / 1000;
  const bounds = new Float32Array(bin, meta.bounds_offset, meta.cases * 6);
  const clamp = (x) => Math.min(Math.max(x, 0), 1);
  let failures = 0;
  let firstFailure = null;
  let worst = { case: -1, ratio: -1 };
  for (let i = 0; i < meta.cases; i++) {
    for (let ch = 0; ch < 3; ch++) {
      const [lo, hi] = [bounds[i * 6 + ch * 2], bounds[i * 6 + ch * 2 + 1]];
      const u = results[i * 8 + ch];
      const c = results[i * 8 + 4 + ch];
      const inside = u >= lo && u <= hi && c >= clamp(lo) && c <= clamp(hi);
      if (!inside) {
        failures += 1;
        firstFailure ??= { case: i, channel: 'rgb'[ch], unclamped: u, clamped: c, lo, hi };
        break;
      }
      const half = (hi - lo) / 2;
      if (Number.isFinite(half) && half > 0) {
        const ratio = Math.abs(u - (lo + hi) / 2) / half;
        if (ratio > worst.ratio) worst = { case: i, channel: 'rgb'[ch], ratio };
      }
    }
  }
  const outcome = { cases: meta.cases, seed: meta.seed, failures, firstFailure, worst, seconds, adapter: state.adapter };
  $('check-result').textContent = failures === 0
    ? `PASSED: ${meta.cases} cases on ${state.adapter}, 0 failures in ${seconds.toFixed(2)} s; closest to its bound: case ${worst.case} (${worst.channel}, ${worst.ratio.toFixed(3)} of the half-width; phongkit conform --seed ${meta.seed} --case ${worst.case})`
    : `FAILED: ${failures} of ${meta.cases} cases outside their intervals; first: case ${firstFailure.case} ${firstFailure.channel} = ${firstFailure.unclamped} not in [${firstFailure.lo}, ${firstFailure.hi}] (phongkit conform --seed ${meta.seed} --case ${firstFailure.case})`;
  return outcome;
}

// ?test: the page checks itself and posts the results.
async function selfTest() {
  const pixelsOf = async (variant, view) => {
    state.variant = variant; state.view = view;
    return new Uint8Array((await redraw()).buffer);
  };
  await report('pixels-precise', await pixelsOf('precise', 'clamped'), 'application/octet-stream');
  await report('pixels-blinn-phong', await pixelsOf('blinn-phong', 'clamped'), 'application/octet-stream');
  await report('pixels-overflow', await pixelsOf('precise', 'overflow'), 'application/octet-stream');
  state.view = 'clamped'; state.variant = 'precise';
  let outcome;
  try { outcome = await check(); } catch (e) { outcome = { error: message(e) }; }
  await report('check', JSON.stringify(outcome));
  // A dropped scene file (the test serves docs/scenes/four-lights.json as dropped.json).
  const text = await (await fetchOk('dropped.json')).text();
  if (loadSceneText(text, 'dropped.json')) {
    await report('pixels-dropped', new Uint8Array((await redraw()).buffer), 'application/octet-stream');
  }
  const bad = JSON.stringify({ ...JSON.parse(text), point_lights: [{ position: [0, 1, 0], color: [1, -1, 1] }] });
  loadSceneText(bad, 'bad.json');
  await report('dropped-error', $('drop-error').textContent, 'text/plain');
  await report('errors', JSON.stringify(errors));
}

async function main() {
  try {
    const { device, hello } = await open((text) => showError(text));
    state.device = device;
    state.adapter = [hello.adapter.vendor, hello.adapter.architecture, hello.adapter.description].filter(Boolean).join(' ') || 'this GPU';
    const scenes = await (await fetchOk('assets/scenes.json')).json();
    $('scene').replaceChildren(...scenes.map((s) => new Option(s, s)));
    $('variant').replaceChildren(...VARIANTS.map((v) => new Option(v, v)));
    const first = scenes.includes('four-lights') ? 'four-lights' : scenes[0];
    $('scene').value = first;
    await loadScene(first);
    wire();
    await redraw();
    if (testing) await selfTest();
  } catch (e) {
    showError(message(e));
    $('status').textContent = 'failed';
    if (testing) await report('errors', JSON.stringify(errors));
  }
}

main();
