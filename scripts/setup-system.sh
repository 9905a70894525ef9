#!/usr/bin/env bash
# Installs the system packages phongkit's tests and commands need, when they are missing:
#   mesa-vulkan-drivers  lavapipe, Mesa's CPU Vulkan driver (GPU conformance)
#   glslang-tools        glslangValidator (compiles the exported GLSL)
#   spirv-tools          spirv-val, spirv-dis (validates SPIR-V)
#   libegl1 libegl-mesa0 libgl1-mesa-dri  EGL and llvmpipe's OpenGL, for wgpu's GL backend
#                        (examples/glsl_include.rs)
#   chromium             SwiftShader's Vulkan driver (/usr/lib/chromium/libvk_swiftshader.so),
#                        the second driver of `phongkit --driver swiftshader`, and the
#                        headless browser of the `browser` backend (Tint) and the web tests
#   nodejs npm           only when the machine has no `npm`: the npm package's tests
#                        (`npm ci --prefix web/test`, from the committed package-lock.json)
# Idempotent: does nothing when all are installed. Without root it prints the apt line.
set -euo pipefail
packages=(mesa-vulkan-drivers glslang-tools spirv-tools libegl1 libegl-mesa0 libgl1-mesa-dri chromium)
command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" -ne 0 ]; then
  echo "setup-system: missing ${missing[*]}; install them with:" >&2
  echo "  sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
  exit 0
fi
echo "setup-system: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
