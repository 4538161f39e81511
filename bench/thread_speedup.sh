#!/usr/bin/env bash
# Two threads against one on the settle scene, with the one-thread run pinned to each core in
# turn: on a virtual machine the two cores need not run at the same speed (a host running
# other work beside one of them), and a one-thread figure from whichever core the scheduler
# picked is then not a baseline. Prints per round the pinned one-thread times, the two-thread
# times with the fixed and the measured split (thread_balance), and three speed-ups:
#   vs fast core   t1(fast core) / t2
#   vs capacity    2 c / t2, c = 1 / (1 / t1(core 0) + 1 / t1(core 1)): the time two perfectly
#                  shared threads would take; on equal cores this is t1 / t2
#   vs slow core   t1(slow core) / t2
#
# Usage: bench/thread_speedup.sh [WORKDIR]         (default build/peers-work)
# Environment: N [10000] particles (box packing of ../shared/peers/gen_packing.py), ROUNDS [3],
#   STEPS [15000], BUILD [build], PEERS [../shared/peers]. Needs taskset and two cores.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
PEERS="${PEERS:-$here/../shared/peers}"
WORK="${1:-$here/build/peers-work}"
N="${N:-10000}"
ROUNDS="${ROUNDS:-3}"
STEPS="${STEPS:-15000}"
BUILD="${BUILD:-$here/build}"
command -v taskset > /dev/null || { echo "taskset not found (util-linux)"; exit 2; }
mkdir -p "$WORK"
data="$WORK/box$N.data"
[ -s "$data" ] || python3 "$PEERS/gen_packing.py" box "$N" "$data" > /dev/null
settle=("$BUILD/examples/settle" --data "$data" --steps "$STEPS")
field() { python3 -c "import json,sys; print(json.loads(sys.argv[1])[sys.argv[2]])" "$1" "$2"; }
printf '%-6s %-9s %-9s %-9s %-9s | %-28s | %-28s\n' round t1_core0 t1_core1 t2_fixed t2_meas \
  "fixed: fast/capacity/slow" "measured: fast/capacity/slow"
for r in $(seq 1 "$ROUNDS"); do
  a=$(field "$(taskset -c 0 "${settle[@]}")" loop_seconds)
  b=$(field "$(taskset -c 1 "${settle[@]}")" loop_seconds)
  f=$(field "$("${settle[@]}" --threads 2 --balance fixed)" loop_seconds)
  m=$(field "$("${settle[@]}" --threads 2 --balance measured)" loop_seconds)
  python3 - "$r" "$a" "$b" "$f" "$m" <<'PY'
import sys
r, a, b, f, m = sys.argv[1], *map(float, sys.argv[2:])
fast, slow = min(a, b), max(a, b)
cap = 1.0 / (1.0 / a + 1.0 / b)
s = lambda t: f"{fast / t:.2f} / {2 * cap / t:.2f} / {slow / t:.2f}"
print(f"{r:<6} {a:<9.3f} {b:<9.3f} {f:<9.3f} {m:<9.3f} | {s(f):<28} | {s(m):<28}")
PY
done
