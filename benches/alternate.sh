#!/usr/bin/env bash
# Speed of two builds of sphpms compared on a noisy machine: runs `bench-one` with each binary
# in turn, N times, and prints the best and median particle-steps/s of each and their ratios.
# usage: benches/alternate.sh BIN_A BIN_B SCENE SIZE STEPS THREADS N
#   e.g. benches/alternate.sh /tmp/sphpms-old target/release/sphpms water 200000 20 2 6
# (build BIN_A from an older commit: git worktree add /tmp/old <commit> && cargo build --release
#  --manifest-path /tmp/old/Cargo.toml)
set -euo pipefail
a=$1 b=$2 scene=$3 size=$4 steps=$5 threads=$6 n=$7
ra=() rb=()
for _ in $(seq "$n"); do
  ra+=("$("$a" bench-one "$scene" "$size" "$steps" "$threads" | tail -1 | cut -d, -f7)")
  rb+=("$("$b" bench-one "$scene" "$size" "$steps" "$threads" | tail -1 | cut -d, -f7)")
done
python3 - "${ra[*]}" "${rb[*]}" <<'PY'
import statistics as st, sys
a = [float(x) / 1e6 for x in sys.argv[1].split()]
b = [float(x) / 1e6 for x in sys.argv[2].split()]
print("A: best %.3f, median %.3f M particle-steps/s" % (max(a), st.median(a)))
print("B: best %.3f, median %.3f M particle-steps/s" % (max(b), st.median(b)))
print("B/A: best %.3f, median %.3f; pairs: %s" % (max(b) / max(a), st.median(b) / st.median(a),
      " ".join("%.2f" % (y / x) for x, y in zip(a, b))))
PY
