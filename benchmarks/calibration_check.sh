#!/usr/bin/env bash
# Benchmark (c): the whole calibration check at about 100,000 and 400,000
# tetrahedra on 1 and 2 MPI ranks (Release build). Meshes are made once by the
# first run from parameters/meshes/cube.geo; the timed runs read the .msh.
# Prints one line per run: cells, ranks, wall time, Newton and CG iterations,
# assembly and solve times, peak memory (all ranks, from /usr/bin/time and
# summary.json). Usage: benchmarks/calibration_check.sh [build dir]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
clbc="${1:-$root/build}/clbc"
work="$root/output/benchmarks"
mkdir -p "$work"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
prm="$root/parameters/calibration_check.prm"
common=(--set "Output/Write VTU=false" --set "Output/Verbosity=0")
for h in 0.035 0.022; do
  mesh="$work/mesh_$h"
  if [ ! -f "$mesh/cube.msh" ]; then
    /usr/bin/time -f "mesh h=$h: %e s (Gmsh through clbc, incl. one solve)" \
      "$clbc" "$prm" "${common[@]}" --set "Mesh/Characteristic length=$h" --set "Output/Directory=$mesh"
  fi
  for ranks in 1 2; do
    out="$work/h${h}_np$ranks"
    /usr/bin/time -o "$out.time" -f "%e %M" mpirun -np "$ranks" "$clbc" "$prm" "${common[@]}" \
      --set "Mesh/Input file=$mesh/cube.msh" --set "Output/Directory=$out"
    /usr/bin/python3 - "$out/summary.json" "$out.time" "$ranks" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); r = s; t = r["timings_rank0"]
wall, rss_kb = open(sys.argv[2]).read().split()
print(f"cells {r['n_cells']:>7}  ranks {sys.argv[3]}  wall {float(wall):6.1f} s (clbc {s['wall_time_s']:.1f} s)  "
      f"Newton {r['newton_iterations']}  CG {r['linear_iterations']}  assembly {t['assembly_s']:.2f} s / {t['assemblies']}  "
      f"solve {t['linear_solve_s']:.2f} s  peak memory {s['peak_memory_MiB_all_ranks']:.0f} MiB (all ranks)  "
      f"E* {r['apparent_young_modulus']/1e9:.4f} GPa")
PY
  done
done
