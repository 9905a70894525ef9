// A TypeScript consumer of the npm package: `tsc --noEmit` must accept it
// (conform/tests/suite/web.rs), so the declarations exist and are strict.
import { glsl, phong, variants, version, type GlslVersion, type VariantName } from "phongkit";
import { weslBundle } from "phongkit/wesl";

const name: VariantName = "blinn-phong";
const include: GlslVersion = "300es";
export const text: string = variants[name] + phong + glsl[include] + version;
export const modules: Record<string, string> = weslBundle.modules;
// @ts-expect-error: not a variant name (an `any` would make this line an error instead)
export const nope: string = variants["phong-nope"];
