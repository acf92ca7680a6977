#!/usr/bin/env bash
# The explicit step on 1 and 2 ranks, on a ~110k- and a ~1M-cell Gmsh cube,
# interleaved in rounds so that the machine's drift hits every configuration
# alike (doc/performance.md, section f). Prints one line per run and, per
# round, the 2-rank speed-up on each mesh (throughput of 2 ranks / 1 rank).
#
#   benchmarks/explicit_scaling.sh [build dir] [rounds] [mesh dir]
#
# Meshes are made with Gmsh from parameters/meshes/cube.geo when missing
# (h = 0.035: 110,785 cells; h = 0.0165: about 1M cells).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
rounds="${2:-3}"
meshes="${3:-$here/output/meshes}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
bench="$build/benchmarks/bench_explicit_step"
[ -x "$bench" ] || { echo "error: $bench not built (Release)" >&2; exit 1; }
mkdir -p "$meshes"
declare -A h=([110k]=0.035 [1m]=0.0165)
for m in 110k 1m; do
  f="$meshes/cube_$m.msh"
  [ -f "$f" ] || gmsh "$here/parameters/meshes/cube.geo" -3 -clmax "${h[$m]}" \
    -format msh4 -o "$f" > /dev/null
done

run() { # ranks mesh steps -> "force step" in ns per cell-step and core
  mpirun -np "$1" --oversubscribe "$bench" "$meshes/cube_$2.msh" "$3" 7 |
    awk '/force loop alone/ {f = $4} /explicit step:/ {s = $3} END {print f, s}'
}
for r in $(seq "$rounds"); do
  for m in 110k 1m; do
    steps=$([ "$m" = 1m ] && echo 10 || echo 40)
    read -r f1 s1 < <(run 1 "$m" "$steps")
    read -r f2 s2 < <(run 2 "$m" "$steps")
    echo "round $r, $m cells: 1 rank: force loop $f1, step $s1 ns;" \
      "2 ranks: force loop $f2, step $s2 ns per cell-step and core;" \
      "$(awk -v a="$s1" -v b="$f1" -v c="$s2" \
        'BEGIN {printf "step/force %.2f (1 rank), 2-rank speed-up %.2f", a / b, 2 * a / c}')"
  done
done
