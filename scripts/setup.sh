#!/usr/bin/env bash
# One command from a fresh Debian 12 machine to a working humsynth: installs the missing Debian
# packages (apt-get update first), configures and builds with a CMake preset, then runs a job:
#
#   bash scripts/setup.sh demo    the main job: humsynth demo (a generated performer through the
#                                 whole pipeline), then says where its report.html is
#   bash scripts/setup.sh test    the whole test suite (ctest); also installs chromium for the
#                                 test that opens report.html in a headless browser
#   bash scripts/setup.sh build   install and build only
#
# With node and npm present it also installs the npm package mujoco-js (MuJoCo 3.x) into the build
# folder for one test. Idempotent: a second run installs nothing and rebuilds only what changed. Works as root or
# through sudo. HUMSYNTH_PRESET=asan selects the sanitizer build; CI=true turns warnings into
# errors.
set -euo pipefail

job="${1:-demo}"
case "$job" in
  demo|test|build) ;;
  *) echo "usage: bash scripts/setup.sh [demo|test|build]" >&2; exit 2 ;;
esac
cd "$(dirname "$0")/.."
preset="${HUMSYNTH_PRESET:-release}"

# Everything comes from Debian 12's own archive.
packages=(
  cmake ninja-build g++ pkg-config
  libeigen3-dev libceres-dev libmujoco-dev libtinyxml2-dev
  libqhull-dev libgl-dev          # MuJoCo's CMake config refers to both
  nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libegl-dev libegl-mesa0 libgl1-mesa-dri liblodepng-dev  # headless pictures (EGL surfaceless)
)
# The browser test renders report.html in headless Chromium; only the test job needs it.
[ "$job" = "test" ] && packages+=(chromium)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -eq 0 ]; then
    as_root=()
  elif command -v sudo >/dev/null 2>&1; then
    as_root=(sudo)
  else
    echo "setup: need root (or sudo) to install: ${missing[*]}" >&2
    exit 1
  fi
  "${as_root[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -q --no-install-recommends \
    "${missing[@]}"
fi

werror=OFF
[ "${CI:-}" = "true" ] && werror=ON
cmake --preset "$preset" -DHUMSYNTH_WERROR="$werror" >/dev/null

# MuJoCo 3.x for the test that exported models load there too: the npm package mujoco-js (MuJoCo
# 3.3.8 as WebAssembly) at the version tests/mujoco3/package-lock.json pins, into the build folder,
# never the source tree. Without npm, or offline, the test skips and says why.
mujoco3="build/$preset/mujoco3"
if command -v npm >/dev/null 2>&1 && command -v node >/dev/null 2>&1; then
  if ! cmp -s tests/mujoco3/package-lock.json "$mujoco3/installed-package-lock.json"; then
    echo "setup: installing mujoco-js into $mujoco3 (npm)"
    if (cd "$mujoco3" && npm ci --no-audit --no-fund --loglevel=error); then
      cp tests/mujoco3/package-lock.json "$mujoco3/installed-package-lock.json"
    else
      echo "setup: npm could not install mujoco-js; the MuJoCo 3.x test will be skipped" >&2
    fi
  fi
else
  echo "setup: no node/npm: the MuJoCo 3.x test will be skipped"
fi
cmake --build --preset "$preset" --parallel "$(nproc)"

humsynth="build/$preset/app/humsynth"
case "$job" in
  demo)
    "$humsynth" --version
    "$humsynth" demo -o build/demo
    echo
    echo "setup: open the report in a browser: file://$(pwd)/build/demo/report.html"
    echo "setup: the avatar in MuJoCo's viewer: mujoco-simulate build/demo/scene.xml" \
      "(Debian package libmujoco-samples)"
    ;;
  test)
    ctest --preset "$preset" --parallel "$(nproc)"
    ;;
  build)
    echo "setup: built $humsynth"
    ;;
esac
