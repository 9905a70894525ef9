// phongkit's WGSL in three.js (web/demo/three-example.js). three's WebGPURenderer draws a
// full-screen quad whose colour node is a wgslFn: phongkit's render shader as plain
// functions (assets/three-VARIANT.wgsl: the library, the scene's phong_shade_scene and
// the ray cast of phongkit render), with the scene's lights and objects declared as WGSL
// consts from the bind group the CPU packed (assets/SCENE.bin). three's own lights and
// materials are not used: the lighting is phongkit's, pixel for pixel as `phongkit render`.
// With `?test` it posts its pixels to /report/three-pixels.
import * as THREE from 'three/webgpu';
import { code, screenCoordinate, wgslFn } from 'three/tsl';

const $ = (id) => document.getElementById(id);
const testing = new URLSearchParams(location.search).has('test');
const errors = [];
const showError = (text) => { errors.push(text); $('error').hidden = false; $('error').textContent += `${text}\n`; };
window.addEventListener('error', (e) => showError(String(e.message)));
window.addEventListener('unhandledrejection', (e) => showError(String(e.reason && e.reason.message || e.reason)));
const report = (name, body, type = 'application/json') =>
  fetch(`/report/${name}`, { method: 'POST', body, headers: { 'content-type': type } });

// WGSL literals that are exactly the f32s of the bind group.
const f = (x) => `${x}f`;
const u = (x) => `${x}u`;

// The WGSL consts standing for the render shader's bind group (the bindings of
// phongkit's generated scene shaders: src/specialise/generate.rs; the byte layout is
// phongkit::layout's: GpuSceneUniform, GpuDirectionalLight 48 bytes, GpuPointLight 64,
// GpuSpotLight 96, GpuRenderParams, GpuRenderObject 80).
function consts(scene, bytes) {
  const at = (binding) => scene.bindings.find((b) => b.binding === binding);
  const view = (binding) => {
    const b = at(binding);
    return { f32: new Float32Array(bytes, b.offset, b.size / 4), u32: new Uint32Array(bytes, b.offset, b.size / 4) };
  };
  const v3 = (a, i) => `vec3<f32>(${f(a[i])}, ${f(a[i + 1])}, ${f(a[i + 2])})`;
  const s = view(0);
  const counts = [s.u32[3], s.u32[7], s.u32[8]];
  const array = (type, count, stride, item) => {
    const items = [];
    for (let i = 0; i < Math.max(count, 1); i++) items.push(item(i * stride));
    return `array<${type}, ${items.length}>(${items.join(', ')})`;
  };
  const d = view(2);
  const p = view(3);
  const sp = view(4);
  const r = view(9);
  const o = view(10);
  const material = (a, i) => `PhongMaterial(${v3(a, i)}, ${v3(a, i + 4)}, ${v3(a, i + 8)}, ${f(a[i + 11])})`;
  const objects = r.u32[3];
  return [
    `const phong_scene = PhongSceneUniform(${v3(s.f32, 0)}, ${u(counts[0])}, ${v3(s.f32, 4)}, ${u(counts[1])}, ${u(counts[2])});`,
    `const phong_directional_lights = ${array('PhongDirectionalLight', counts[0], 12, (k) => `PhongDirectionalLight(${v3(d.f32, k)}, ${v3(d.f32, k + 4)}, ${v3(d.f32, k + 8)})`)};`,
    `const phong_point_lights = ${array('PhongPointLight', counts[1], 16, (k) => `PhongPointLight(${v3(p.f32, k)}, ${v3(p.f32, k + 4)}, ${v3(p.f32, k + 8)}, ${v3(p.f32, k + 12)})`)};`,
    `const phong_spot_lights = ${array('PhongSpotLight', counts[2], 24, (k) => `PhongSpotLight(${v3(sp.f32, k)}, ${v3(sp.f32, k + 4)}, ${v3(sp.f32, k + 8)}, ${v3(sp.f32, k + 12)}, ${v3(sp.f32, k + 16)}, ${f(sp.f32[k + 19])}, ${f(sp.f32[k + 20])})`)};`,
    `const render_params = RenderParams(${v3(r.f32, 0)}, ${u(objects)}, ${v3(r.f32, 4)}, ${f(r.f32[7])}, ${v3(r.f32, 8)}, ${f(r.f32[11])}, ${v3(r.f32, 12)}, ${v3(r.f32, 16)});`,
    `const render_objects = ${array('RenderObject', objects, 20, (k) => `RenderObject(${material(o.f32, k)}, ${v3(o.f32, k + 12)}, ${u(o.u32[k + 15])}, ${v3(o.f32, k + 16)}, ${f(o.f32[k + 19])})`)};`,
  ].join('\n');
}

async function main() {
  const name = 'four-lights';
  const variant = new URLSearchParams(location.search).get('variant') || 'precise';
  const scene = await (await fetch(`assets/${name}.json`)).json();
  const bytes = await (await fetch(`assets/${name}.bin`)).arrayBuffer();
  const functions = await (await fetch(`assets/three-${variant}.wgsl`)).text();
  const { width, height } = scene;

  const renderer = new THREE.WebGPURenderer({ canvas: $('picture'), antialias: false });
  await renderer.init();
  if (!renderer.backend.isWebGPUBackend) throw new Error('three.js fell back to WebGL: this browser has no WebGPU');
  renderer.setPixelRatio(1);
  renderer.setSize(width, height, false);

  // The library and the scene as one code node; the colour node calls it per pixel.
  const phongkit = code(`${functions}\n${consts(scene, bytes)}\n`);
  const pixel = wgslFn('fn phongkit_pixel(pixel: vec2f) -> vec4f { return phongkit_render_pixel(pixel); }', [phongkit]);
  const material = new THREE.MeshBasicNodeMaterial();
  material.colorNode = pixel({ pixel: screenCoordinate });
  const quad = new THREE.QuadMesh(material);

  const target = new THREE.RenderTarget(width, height, { type: THREE.FloatType, depthBuffer: false });
  renderer.setRenderTarget(target);
  quad.render(renderer);
  const pixels = await renderer.readRenderTargetPixelsAsync(target, 0, 0, width, height);
  renderer.setRenderTarget(null);
  quad.render(renderer); // and on the canvas, for a visitor
  $('status').textContent = `${name} (${variant}) by three.js ${THREE.REVISION} on WebGPU, lit by phongkit's WGSL`;
  if (testing) await report('three-pixels', new Uint8Array(pixels.buffer, pixels.byteOffset, pixels.byteLength), 'application/octet-stream');
}

main()
  .catch((e) => showError(String(e && e.message || e)))
  .finally(() => testing && report('three-errors', JSON.stringify(errors)));
