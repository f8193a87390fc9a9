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
#   ./setup.sh --test     install + build + ParaView (below) + Xvfb + run the tests (ctest)
#   ./setup.sh --paraview install + build + ParaView for viewing runs: Debian's GUI package
#                         (`paraview --state=OUT/open_in_paraview.pvsm` needs nothing more), and
#                         ParaView's Python unpacked into BUILD_DIR/paraview-python for
#                         BUILD_DIR/pvbatch (python3-paraview conflicts with python3-vtk9, which
#                         libvtk9-dev needs: it is unpacked beside the build, never installed)
#   ./setup.sh --sanitize install + an AddressSanitizer/UndefinedBehaviorSanitizer build of the
#                         particle engine and its tests (build-asan, without the deal.II model),
#                         with PULVIS_ASSERT on (the internal invariants checked as it runs)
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

SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO=sudo

# Installs the packages given that are missing.
install_packages() {
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "setup: installing ${missing[*]}"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
  else
    echo "setup: all packages present"
  fi
}

# ParaView beside the build: the GUI package (no conflict), and python3-paraview of the same
# version unpacked (dpkg-deb -x, not installed) into BUILD_DIR/paraview-python, with a pvbatch
# wrapper that puts it on PYTHONPATH. The system's python3-vtk9 stays as it is.
install_paraview() {
  install_packages paraview "$@"
  local version dest="$BUILD_DIR/paraview-python" tmp
  version=$(dpkg-query -W -f='${Version}' paraview)
  if [ "$(cat "$dest/.version" 2>/dev/null)" != "$version" ]; then
    tmp=$(mktemp -d)
    if (cd "$tmp" && apt-get download -qq "python3-paraview=$version" 2>/dev/null) &&
      dpkg-deb -x "$tmp"/python3-paraview_*.deb "$tmp/root"; then
      rm -rf "$dest" && mkdir -p "$dest"
      cp -a "$tmp/root/usr/lib/python3/dist-packages/." "$dest/"
      echo "$version" >"$dest/.version"
      echo "setup: ParaView's Python $version unpacked into $dest"
    else
      echo "setup: could not download python3-paraview=$version; the script test is skipped" >&2
    fi
    rm -rf "$tmp"
  fi
  cat >"$BUILD_DIR/pvbatch" <<WRAPPER
#!/bin/sh
# pvbatch with ParaView's Python unpacked by setup.sh (python3-paraview is not installed).
PYTHONPATH="$(cd "$dest" && pwd)\${PYTHONPATH:+:\$PYTHONPATH}" exec pvbatch "\$@"
WRAPPER
  chmod +x "$BUILD_DIR/pvbatch"
}

install_packages "${PACKAGES[@]}"

if [ "${1:-}" = "--sanitize" ]; then
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPULVIS_SANITIZE=ON \
    -DPULVIS_BUILD_BENCH=OFF -DPULVIS_ASSERTS=ON -DCMAKE_DISABLE_FIND_PACKAGE_deal.II=ON >/dev/null
  cmake --build build-asan -j "$JOBS"
  cd build-asan
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    exec ctest --output-on-failure -j "$JOBS" -L "unit|verification|regression" -LE long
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
    install_paraview xvfb xauth
    cd "$BUILD_DIR"
    exec ctest --output-on-failure -j "$JOBS" -LE benchmark
    ;;
  --paraview)
    install_paraview
    echo "setup: open a run with  paraview --state=OUT/open_in_paraview.pvsm  (GUI), or"
    echo "       $BUILD_DIR/pvbatch OUT/open_in_paraview.py --screenshot view.png"
    ;;
  "") ;;
  *) echo "setup: unknown option $1 (use --run, --test, --paraview or --sanitize)" >&2; exit 2 ;;
esac
