#!/bin/sh
# The sweep target of issue 14: 1e6 points of the exact first 5 poles
# (a kL/EI sweep of the default system), on 1 thread and on every core.
# Usage: bench/sweep.sh [SLEW] [POINTS]
SLEW=${1:-build/slew}
N=${2:-1000000}
for t in 1 $(nproc); do
  s=$(date +%s.%N)
  "$SLEW" sweep --vary Kp=1:3000:"$N":log --compute poles --modes 5 \
    --threads "$t" -o /dev/null || exit 1
  e=$(date +%s.%N)
  echo "sweep: $N points, exact first 5 poles, $t thread(s): $(awk "BEGIN {print $e - $s}") s"
done
