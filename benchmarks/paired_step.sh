#!/bin/bash
# Two bench_explicit_step binaries timed alternately on one mesh, 1 rank
# (doc/performance.md, section f): per pair the medians of 5 rounds and the
# ratios A/B, so that the machine's drift hits both alike.
# usage: paired_step.sh mesh steps pairs binA binB
[ $# -eq 5 ] || { echo "usage: $0 mesh steps pairs binA binB" >&2; exit 1; }
mesh=$1; steps=$2; pairs=$3; A=$4; B=$5
for i in $(seq $pairs); do
  a=$($A $mesh $steps 5 2>&1 | awk '/^force loop/{f=$4} /^explicit step/{s=$3} END{print f, s}')
  b=$($B $mesh $steps 5 2>&1 | awk '/^force loop/{f=$4} /^explicit step/{s=$3} END{print f, s}')
  echo "$a $b" | awk '{printf "A force %.1f step %.1f | B force %.1f step %.1f | A/B force %.3f step %.3f\n", $1,$2,$3,$4,$1/$3,$2/$4}'
done
