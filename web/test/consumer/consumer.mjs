// A consumer of the npm package, as a web project uses it. conform/tests/suite/web.rs runs
// it in a temporary project that installed the packed tarball, and compares what it prints
// (JSON) with the crate: the strings, the files the exports resolve to, and a user shader
// linked by the `wesl` linker from the package's WESL bundle.
import { readFileSync } from "node:fs";
import { fileURLToPath } from "node:url";
import { glsl, phong, variants, version } from "phongkit";
import { weslBundle } from "phongkit/wesl";
import { link } from "wesl";

const file = (specifier) => readFileSync(fileURLToPath(import.meta.resolve(specifier)), "utf8");

// A compute shader on the library and the stable variant, imported side by side: the
// linker keeps the two `phong_point`s apart. Each variant's module is a whole library, so
// its structs are its own types (a precise PhongPointLight is not a stable one).
const user = `import phongkit::phong::{PhongMaterial, PhongPointLight, phong_point, phong_saturate};
import phongkit::variants::stable::{PhongMaterial as StableMaterial, PhongPointLight as StableLight, phong_point as stable_point};

@group(0) @binding(0) var<storage, read> lights: array<PhongPointLight>;
@group(0) @binding(1) var<storage, read_write> colours: array<vec4f>;
@group(0) @binding(2) var<storage, read> stable_lights: array<StableLight>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3u) {
  let m = PhongMaterial(vec3f(0.1), vec3f(0.5), vec3f(0.3), 32.0);
  let sm = StableMaterial(vec3f(0.1), vec3f(0.5), vec3f(0.3), 32.0);
  let p = vec3f(f32(id.x) * 0.01, 0.0, 0.0);
  let n = vec3f(0.0, 1.0, 0.0);
  let v = vec3f(0.0, 2.0, 5.0) - p;
  colours[id.x] = vec4f(phong_saturate(phong_point(lights[0], m, p, n, v) + stable_point(stable_lights[0], sm, p, n, v)), 1.0);
}
`;
const linked = await link({ weslSrc: { "main.wesl": user }, rootModuleName: "main", libs: [weslBundle] });

console.log(JSON.stringify({
  version,
  phong,
  variants,
  glsl,
  files: {
    "wgsl/phong.wgsl": file("phongkit/wgsl/phong.wgsl"),
    "wgsl/phong-stable.wgsl": file("phongkit/wgsl/phong-stable.wgsl"),
    "glsl/phong-300es.glsl": file("phongkit/glsl/phong-300es.glsl"),
  },
  linked: linked.dest,
}));
