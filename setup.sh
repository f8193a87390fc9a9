#!/usr/bin/env bash
# Pulvis setup: installs the Debian packages the project needs (skipping what is present),
# configures and builds (Release), then optionally runs the default scene or the test suite.
#
#   ./setup.sh            install + build
#   ./setup.sh --run      install + build + run the default coupled case, the documented short
#                         variant (cases/heated_plate_spreading/scene_short.yaml, a few minutes;
#                         output in out/heated_plate_spreading)
#   ./setup.sh --run --full   the full case (scene.yaml; output in out/heated_plate_spreading_full)
#                         further arguments go to `pulvis run` (e.g. --set key=value)
#   ./setup.sh --test     install + build + run the tests (ctest)
#   ./setup.sh --sanitize install + an AddressSanitizer/UndefinedBehaviorSanitizer build of the
#                         particle engine and its tests (build-asan, without the deal.II model)
#
# Environment: BUILD_DIR (default build), JOBS (default: number of cores), PULVIS_WERROR=ON
# (warnings are errors; CI sets it).
set -euo pipefail
cd "$(dirname "$0")"

BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}
DEFAULT_CASE=cases/heated_plate_spreading

PACKAGES=(
  build-essential cmake ninja-build pkg-config clang-format
  libfmt-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libvtk9-dev libeigen3-dev libhdf5-openmpi-dev voro++-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib
  liggghts
  libdeal.ii-dev openmpi-bin
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present"
fi

if [ "${1:-}" = "--sanitize" ]; then
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPULVIS_SANITIZE=ON \
    -DPULVIS_BUILD_BENCH=OFF -DCMAKE_DISABLE_FIND_PACKAGE_deal.II=ON >/dev/null
  cmake --build build-asan -j "$JOBS"
  cd build-asan
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    exec ctest --output-on-failure -j "$JOBS" -L "unit|verification|regression"
fi

cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPULVIS_WERROR="${PULVIS_WERROR:-OFF}" >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS"

case "${1:-}" in
  --run)
    shift
    if [ "${1:-}" = "--full" ]; then
      shift
      exec "$BUILD_DIR/pulvis" run "$DEFAULT_CASE/scene.yaml" --out out/heated_plate_spreading_full "$@"
    fi
    exec "$BUILD_DIR/pulvis" run "$DEFAULT_CASE/scene_short.yaml" --out out/heated_plate_spreading "$@"
    ;;
  --test)
    cd "$BUILD_DIR"
    exec ctest --output-on-failure -j "$JOBS" -LE benchmark
    ;;
  "") ;;
  *) echo "setup: unknown option $1 (use --run, --test or --sanitize)" >&2; exit 2 ;;
esac
