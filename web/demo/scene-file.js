// A scene file of the visitor's own, for the live demo (web/demo/scene-file.js): parsed
// with phongkit's defaults (src/scene/file.rs) and packed into the generic render
// shader's bind group as `phongkit export --demo` packs the docs scenes
// (conform/src/demo.rs), so that the page treats both alike. Arithmetic that sets a bit
// of the bind group is done in f32 (Math.fround), as phongkit's Rust does; an error names
// the field, as `phongkit` does.

const F = Math.fround;
const LIMIT = { coordinate: 1e18, color: 1e6, shininess: 1e6, attenuation: 1e6 };

function fail(path, problem) {
  throw new Error(`${path}: ${problem}`);
}

function vec3(value, path, required = true) {
  if (value === undefined) {
    if (required) fail(path, 'missing');
    return undefined;
  }
  if (!Array.isArray(value) || value.length !== 3 || !value.every((x) => typeof x === 'number' && Number.isFinite(x))) {
    fail(path, `expected [x, y, z] of finite numbers, got ${JSON.stringify(value)}`);
  }
  return value.map(F);
}

function inRange(v, lo, hi, path) {
  if (v.some((x) => x < lo || x > hi)) fail(path, `components must lie in [${lo}, ${hi}], got ${JSON.stringify(v)}`);
  return v;
}

const color = (v, path) => inRange(vec3(v, path), 0, LIMIT.color, path);
const coordinate = (v, path) => inRange(vec3(v, path), -LIMIT.coordinate, LIMIT.coordinate, path);

function known(object, path, fields) {
  if (object === null || typeof object !== 'object' || Array.isArray(object)) fail(path, 'expected an object');
  for (const key of Object.keys(object)) {
    if (!fields.includes(key)) fail(`${path}.${key}`.replace(/^\./, ''), `unknown field, expected one of ${fields.join(', ')}`);
  }
  return object;
}

function list(value, path) {
  if (value === undefined) return [];
  if (!Array.isArray(value)) fail(path, 'expected a list');
  return value;
}

// Mirrors src/scene/file.rs `merge`: the object's own field, else the scene's; ambient
// defaults to the resulting diffuse, specular to 0, shininess to 32.
function material(scene, own, path) {
  known(own, path, ['ambient', 'diffuse', 'specular', 'shininess']);
  const pick = (name) => (own[name] !== undefined
    ? [`${path}.${name}`, own[name]]
    : [`material.${name}`, scene[name]]);
  const [dPath, d] = pick('diffuse');
  if (d === undefined) fail(`${path}.diffuse`, "missing: give `diffuse` in the object's or the scene's material");
  const diffuse = color(d, dPath);
  const [aPath, a] = pick('ambient');
  const ambient = a === undefined ? diffuse : color(a, aPath);
  const [sPath, s] = pick('specular');
  const specular = s === undefined ? [0, 0, 0] : color(s, sPath);
  const [nPath, n] = pick('shininess');
  const shininess = n === undefined ? 32 : F(n);
  if (!(typeof n === 'number' || n === undefined) || !(shininess > 0 && shininess <= LIMIT.shininess)) {
    fail(nPath, `must be > 0 and at most 1e6, got ${n}`);
  }
  return { ambient, diffuse, specular, shininess };
}

function attenuation(value, path) {
  if (value === undefined) return [1, 0, 0];
  const v = inRange(vec3(value, path), 0, LIMIT.attenuation, path);
  if (v.every((x) => x === 0)) fail(path, 'must not be all zero');
  return v;
}

// cos of an angle in degrees, exact at 0, 90 and 180 (src/scene/mod.rs `cos_deg`).
function cosDeg(deg) {
  if (deg === 0) return 1;
  if (deg === 90) return 0;
  if (deg === 180) return -1;
  return F(Math.cos(deg * (Math.PI / 180)));
}

// The scene of a scene file's JSON text (TOML is the command line's only).
export function parseSceneFile(text) {
  let file;
  try {
    file = JSON.parse(text);
  } catch (e) {
    throw new Error(`not JSON: ${e.message}`);
  }
  known(file, '', ['ambient_light', 'camera', 'material', 'directional_lights', 'point_lights', 'spot_lights', 'fragments', 'objects', 'background']);
  const sceneMaterial = known(file.material ?? {}, 'material', ['ambient', 'diffuse', 'specular', 'shininess']);
  const directional = list(file.directional_lights, 'directional_lights').map((l, i) => {
    const p = `directional_lights[${i}]`;
    known(l, p, ['direction', 'color', 'specular']);
    const c = color(l.color, `${p}.color`);
    return { direction: vec3(l.direction, `${p}.direction`), color: c, specular: l.specular === undefined ? c : color(l.specular, `${p}.specular`) };
  });
  const point = list(file.point_lights, 'point_lights').map((l, i) => {
    const p = `point_lights[${i}]`;
    known(l, p, ['position', 'color', 'specular', 'attenuation']);
    const c = color(l.color, `${p}.color`);
    return {
      position: coordinate(l.position, `${p}.position`),
      color: c,
      specular: l.specular === undefined ? c : color(l.specular, `${p}.specular`),
      attenuation: attenuation(l.attenuation, `${p}.attenuation`),
    };
  });
  const spot = list(file.spot_lights, 'spot_lights').map((l, i) => {
    const p = `spot_lights[${i}]`;
    known(l, p, ['position', 'direction', 'color', 'specular', 'attenuation', 'inner_cutoff_deg', 'outer_cutoff_deg']);
    for (const k of ['inner_cutoff_deg', 'outer_cutoff_deg']) {
      if (!(typeof l[k] === 'number' && l[k] >= 0 && l[k] <= 180)) fail(`${p}.${k}`, `must lie in [0, 180], got ${l[k]}`);
    }
    const [inner, outer] = [F(l.inner_cutoff_deg), F(l.outer_cutoff_deg)];
    if (inner > outer) fail(`${p}.inner_cutoff_deg`, `must not exceed outer_cutoff_deg (${inner} > ${outer})`);
    const c = color(l.color, `${p}.color`);
    return {
      position: coordinate(l.position, `${p}.position`),
      direction: vec3(l.direction, `${p}.direction`),
      color: c,
      specular: l.specular === undefined ? c : color(l.specular, `${p}.specular`),
      attenuation: attenuation(l.attenuation, `${p}.attenuation`),
      cosInner: cosDeg(inner),
      cosOuter: cosDeg(outer),
    };
  });
  const objects = list(file.objects, 'objects').map((o, i) => {
    const p = `objects[${i}]`;
    known(o, p, ['sphere', 'plane', 'material']);
    const m = material(sceneMaterial, o.material ?? {}, `${p}.material`);
    if ((o.sphere === undefined) === (o.plane === undefined)) fail(p, 'give exactly one of `sphere` or `plane`');
    if (o.sphere) {
      known(o.sphere, `${p}.sphere`, ['center', 'radius']);
      const r = o.sphere.radius;
      if (!(typeof r === 'number' && r > 0 && r <= LIMIT.coordinate)) fail(`${p}.sphere.radius`, `must be > 0 and at most 1e18, got ${r}`);
      return { kind: 0, a: coordinate(o.sphere.center, `${p}.sphere.center`), b: [0, 0, 0], radius: F(r), material: m };
    }
    known(o.plane, `${p}.plane`, ['point', 'normal']);
    return { kind: 1, a: coordinate(o.plane.point, `${p}.plane.point`), b: coordinate(o.plane.normal, `${p}.plane.normal`), radius: 0, material: m };
  });
  if (objects.length === 0) fail('objects', 'rendering needs at least one sphere or plane');
  let camera = [0, 0, 0];
  let view = { lookAt: [0, 0, 0], up: [0, 1, 0], fov: 45 };
  if (Array.isArray(file.camera)) {
    camera = coordinate(file.camera, 'camera');
  } else if (file.camera !== undefined) {
    known(file.camera, 'camera', ['position', 'look_at', 'up', 'fov_deg']);
    camera = coordinate(file.camera.position, 'camera.position');
    view = {
      lookAt: file.camera.look_at === undefined ? view.lookAt : coordinate(file.camera.look_at, 'camera.look_at'),
      up: file.camera.up === undefined ? view.up : vec3(file.camera.up, 'camera.up'),
      fov: file.camera.fov_deg === undefined ? 45 : F(file.camera.fov_deg),
    };
    if (!(view.fov > 0 && view.fov < 180)) fail('camera.fov_deg', `must lie in (0, 180), got ${view.fov}`);
  }
  return {
    ambientLight: file.ambient_light === undefined ? [0, 0, 0] : color(file.ambient_light, 'ambient_light'),
    camera, view, directional, point, spot, objects,
    background: file.background === undefined ? [0, 0, 0] : color(file.background, 'background'),
  };
}

// f32 vector arithmetic, operation by operation as glam does it.
const sub = (a, b) => a.map((x, i) => F(x - b[i]));
const scale = (a, s) => a.map((x) => F(x * s));
const dot = (a, b) => F(F(F(a[0] * b[0]) + F(a[1] * b[1])) + F(a[2] * b[2]));
const normalize = (a) => scale(a, F(1 / F(Math.sqrt(dot(a, a)))));
const cross = (a, b) => [
  F(F(a[1] * b[2]) - F(b[1] * a[2])),
  F(F(a[2] * b[0]) - F(b[2] * a[0])),
  F(F(a[0] * b[1]) - F(b[0] * a[1])),
];

// The generic render shader's bindings (conform/src/demo.rs writes the same for the docs
// scenes): binding, kind, bytes. Arrays hold the generic limits (16, 256, 64 lights).
const LAYOUT = [[0, 'storage', 48], [2, 'uniform', 16 * 48], [3, 'uniform', 256 * 64], [4, 'storage', 64 * 96], [9, 'uniform', 80]];

// `scene` packed as phongkit::layout packs it: the page's SCENE.json and SCENE.bin.
export function packScene(scene, name, width, height) {
  const limits = { directional: 16, point: 256, spot: 64 };
  for (const k of Object.keys(limits)) {
    if (scene[k].length > limits[k]) fail(`${k === 'directional' ? 'directional' : k}_lights`, `at most ${limits[k]} in the generic shader, got ${scene[k].length}`);
  }
  const layout = [...LAYOUT, [10, 'storage', scene.objects.length * 80]];
  const bindings = [];
  let size = 0;
  for (const [binding, kind, bytes] of layout) {
    bindings.push({ binding, kind, offset: size, size: bytes });
    size += bytes;
  }
  const bytes = new ArrayBuffer(size);
  const f32 = new Float32Array(bytes);
  const u32 = new Uint32Array(bytes);
  const at = (binding) => bindings.find((b) => b.binding === binding).offset / 4;
  const put = (i, v) => f32.set(v, i);
  // Binding 0: PhongSceneUniform.
  put(at(0), scene.ambientLight); u32[at(0) + 3] = scene.directional.length;
  put(at(0) + 4, scene.camera); u32[at(0) + 7] = scene.point.length; u32[at(0) + 8] = scene.spot.length;
  scene.directional.forEach((l, i) => { const o = at(2) + i * 12; put(o, l.direction); put(o + 4, l.color); put(o + 8, l.specular); });
  scene.point.forEach((l, i) => { const o = at(3) + i * 16; put(o, l.position); put(o + 4, l.color); put(o + 8, l.specular); put(o + 12, l.attenuation); });
  scene.spot.forEach((l, i) => {
    const o = at(4) + i * 24;
    put(o, l.position); put(o + 4, l.direction); put(o + 8, l.color); put(o + 12, l.specular); put(o + 16, l.attenuation);
    f32[o + 19] = l.cosInner; f32[o + 20] = l.cosOuter;
  });
  // Binding 9: RenderParams, the camera basis of conform/src/render/mod.rs `Camera::new`.
  const forward = normalize(sub(scene.view.lookAt, scene.camera));
  const right = normalize(cross(forward, scene.view.up));
  const up = cross(right, forward);
  const h = F(Math.tan(F(F(scene.view.fov * F(F(Math.PI) / 180)) / 2)));
  const aspect = F(width / height);
  const p = at(9);
  put(p, scene.camera); u32[p + 3] = scene.objects.length;
  put(p + 4, forward); f32[p + 7] = width;
  put(p + 8, scale(right, F(h * aspect))); f32[p + 11] = height;
  put(p + 12, scale(up, h)); put(p + 16, scene.background);
  scene.objects.forEach((ob, i) => {
    const o = at(10) + i * 20;
    put(o, ob.material.ambient); put(o + 4, ob.material.diffuse); put(o + 8, ob.material.specular); f32[o + 11] = ob.material.shininess;
    put(o + 12, ob.a); u32[o + 15] = ob.kind; put(o + 16, ob.b); f32[o + 19] = ob.radius;
  });
  const offset = (binding, index, stride, field) => bindings.find((b) => b.binding === binding).offset + index * stride + field;
  const json = {
    name, width, height, bindings,
    points: scene.point.map((_, i) => ({ position: offset(3, i, 64, 0), attenuation: offset(3, i, 64, 48) })),
    spots: scene.spot.map((_, i) => ({ position: offset(4, i, 96, 0), attenuation: offset(4, i, 96, 64), cos_inner: offset(4, i, 96, 76), cos_outer: offset(4, i, 96, 80) })),
    objects: scene.objects.map((_, i) => ({ shininess: offset(10, i, 80, 44) })),
  };
  return { json, bytes };
}
