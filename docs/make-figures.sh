#!/bin/sh
# Regenerates docs/figures/* (the figures and data of docs/model-accuracy.md)
# with the slew CLI itself. Usage: docs/make-figures.sh [PATH_TO_SLEW]
# (default build/slew). Takes about a minute.
set -eu
SLEW=${1:-build/slew}
cd "$(dirname "$0")/.."
F=docs/figures
mkdir -p "$F"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

# The default system with strong velocity feedback (Kv = 15 V s/rad:
# b_v = 0.80 N m s/rad, b = 0.45), and with a soft servo (kL/EI = 0.05).
sed 's/^Kv = 0 .*/Kv = 15/' examples/default.ini > "$TMP/damped.ini"
sed 's/^Kp = 157.5 .*/Kp = 7.875/' examples/default.ini > "$TMP/soft.ini"
sed 's/^inertia = 0 .*/inertia = 0.4/' examples/default.ini > "$TMP/heavy.ini"

MODELS=case1,case2,case3,servo
# 1. where each model gets the first two poles within 1%, against kL/EI
for s in default:examples/default.ini hub-inertia:examples/hub-inertia.ini \
         heavy-hub:"$TMP/heavy.ini" damped:"$TMP/damped.ini"; do
    name=${s%%:*}
    file=${s#*:}
    "$SLEW" compare "$file" --map --from 1e-3 --to 1e4 --points 57 --modes 4 \
        --model $MODELS --format json -o "$F/map-$name.json" \
        --plot "$F/map-$name.svg"
done
# 2. convergence of the worst pole error with modes, default and geared
"$SLEW" compare examples/default.ini --modes 1..10 --format json \
    -o "$F/compare-default.json" --plot "$F/convergence-default.svg"
"$SLEW" compare examples/geared.ini --modes 1..10 --format json \
    -o "$F/compare-geared.json" --plot "$F/convergence-geared.svg"
"$SLEW" compare examples/hub-inertia.ini --modes 1..10 --format json \
    -o "$F/compare-hub-inertia.json" --plot "$F/convergence-hub-inertia.svg"
"$SLEW" compare "$TMP/damped.ini" --modes 1..10 --format json \
    -o "$F/compare-damped.json" --plot "$F/convergence-damped.svg"
"$SLEW" compare "$TMP/soft.ini" --modes 1..10 --format json \
    -o "$F/compare-soft.json" --plot "$F/convergence-soft.svg"
# 3. Bode plots, exact against the paper's models with 4 modes
"$SLEW" bode examples/default.ini --model exact,$MODELS --modes 4 \
    --output hub --plot "$F/bode-default-hub.svg" -o "$TMP/x"
"$SLEW" bode examples/default.ini --model exact,$MODELS --modes 4 \
    --output tip --plot "$F/bode-default-tip.svg" -o "$TMP/x"
"$SLEW" bode "$TMP/soft.ini" --model exact,$MODELS --modes 4 \
    --output tip --plot "$F/bode-soft-tip.svg" -o "$TMP/x"
"$SLEW" bode "$TMP/damped.ini" --model exact,$MODELS --modes 4 \
    --output tipdef --plot "$F/bode-damped-tipdef.svg" -o "$TMP/x"
# the paper's Discussion: tip vibration against hub friction (slew sim)
"$SLEW" friction-map --points 13 -o "$F/friction-map.txt" \
    --plot "$F/friction-map.svg"
echo "figures written to $F"
