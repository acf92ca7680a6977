#!/usr/bin/env bash
# Sets up clbc on a fresh Debian 12 machine and builds it (Release), then
#   scripts/setup.sh          runs the main job (built-in defaults)
#   scripts/setup.sh --test   runs the test suite (ctest, without the
#                             paper-size runs of the label 'validation')
#   scripts/setup.sh --validation  runs those (before a release)
#   scripts/setup.sh --build  only builds
# Installs the Debian packages it needs when they are missing (needs root).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CLBC_BUILD_DIR:-$here/build}"
mode="${1:-run}"

packages=(build-essential cmake git libdeal.ii-dev gmsh numdiff openmpi-bin
          python3 python3-vtk9 python3-numpy python3-matplotlib python3-h5py libgtest-dev
          libbenchmark-dev nlohmann-json3-dev ccache procps)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "== installing Debian packages: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "error: these packages are missing and installing them needs root: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  # the log goes under the build directory: a file in the source tree would
  # make the checkout dirty, and the program report its revision as -dirty
  mkdir -p "$build"
  apt_log="$build/apt.log"
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" > "$apt_log" 2>&1 ||
    { tail -20 "$apt_log"; echo "error: apt-get install failed (log: $apt_log)" >&2; exit 1; }
fi

# mpirun as root (CI runs as root)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

echo "== configuring and building in $build (Release)"
mkdir -p "$build"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release > "$build/cmake.log" 2>&1 ||
  { tail -30 "$build/cmake.log"; echo "error: cmake failed (log: $build/cmake.log)" >&2; exit 1; }
# the main job needs the program only: the tests and benchmarks are about
# as long to compile again (doc/performance.md (o))
case "$mode" in
  run|--run) cmake --build "$build" -j "$(nproc)" --target clbc ;;
  *) cmake --build "$build" -j "$(nproc)" ;;
esac

case "$mode" in
  --build) ;;
  --test)
    echo "== running the test suite (without the label 'validation')"
    cd "$build" && ctest -j "$(nproc)" --output-on-failure --timeout 900 -LE validation ;;
  --validation)
    echo "== running the validation runs at the paper's sizes (label 'validation')"
    cd "$build" && ctest -j "$(nproc)" --output-on-failure -L validation ;;
  run|--run)
    # the main job: the paper's notched beam under impact (Case III) on the
    # coarse default mesh, on 2 MPI ranks, then its plots
    echo "== running the main job: the notched beam under impact, Case III (2 MPI ranks)"
    mkdir -p "$here/output" && cd "$here"
    mpirun -np 2 --oversubscribe "$build/clbc" parameters/beam_case_III.prm \
      --set "Output/Directory=output/default" || status=$?
    /usr/bin/python3 scripts/plot_fracture.py output/default
    echo "== results in $here/output/default: summary.json, crack.csv, energy.csv,"
    echo "   roughness.csv, crack_area.png, crack_speed.png, crack_front.png,"
    echo "   roughness.png, energy.png; open solution.pvd and crack_surface.pvd in"
    echo "   ParaView (or: xvfb-run -a pvbatch scripts/render_crack.py output/default)"
    exit "${status:-0}" ;;
  *)
    echo "usage: scripts/setup.sh [--test|--validation|--build]" >&2; exit 2 ;;
esac
