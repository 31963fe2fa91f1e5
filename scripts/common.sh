# Shared by scripts/test and scripts/demo: install missing Debian packages, configure and build.
# Sourced, not run. Set NLBT_PRESET to choose the CMake preset (default: release).

NLBT_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# Every dependency is a Debian 12 package.
NLBT_PACKAGES=(
  cmake ninja-build g++ pkg-config
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers
  libegl-dev libegl-mesa0 libgl1-mesa-dri libgl-dev libepoxy-dev
  glslang-dev glslang-tools spirv-tools
  libglm-dev libopenmesh-dev libembree-dev libtbb-dev libmeshoptimizer-dev
  doctest-dev libtinygltf-dev libstb-dev nlohmann-json3-dev
  libglfw3-dev libimgui-dev xvfb   # `nlbt view`, and its test under a virtual X server
  assimp-testmodels   # glTF files written by others, for the foreign-scene tests
)

nlbt_install_packages() {
  local missing=()
  for p in "${NLBT_PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    return 0
  fi
  if [ "$(id -u)" -ne 0 ]; then
    echo "nlbt: these Debian packages are missing; install them, then run this again:" >&2
    echo "  sudo apt-get install -y --no-install-recommends ${missing[*]}" >&2
    exit 1
  fi
  echo "nlbt: installing Debian packages: ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q >&2 || { echo "nlbt: apt-get update failed" >&2; exit 1; }
  apt-get install -y -q --no-install-recommends "${missing[@]}" >&2 || { echo "nlbt: apt-get install failed" >&2; exit 1; }
}

nlbt_build() {
  local preset="${NLBT_PRESET:-release}"
  cmake --preset "$preset" -S "$NLBT_ROOT" >&2 || exit 1
  cmake --build --preset "$preset" >&2 || exit 1
  NLBT_BUILD_DIR="$NLBT_ROOT/build/$preset"
}

# Software rendering needs these on a machine without a GPU; harmless with one.
export EGL_PLATFORM="${EGL_PLATFORM:-surfaceless}"
