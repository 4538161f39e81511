#!/usr/bin/env bash
# Two threads against one on the settle (or drum) scene, with the one-thread run pinned to each core in
# turn: on a virtual machine the two cores need not run at the same speed (a host running
# other work beside one of them), and a one-thread figure from whichever core the scheduler
# picked is then not a baseline. Prints per round the pinned one-thread times, the two-thread
# times with the fixed and the measured split (thread_balance), and three speed-ups:
#   vs fast core   t1(fast core) / t2
#   vs capacity    2 c / t2, c = 1 / (1 / t1(core 0) + 1 / t1(core 1)): the time two perfectly
#                  shared threads would take; on equal cores this is t1 / t2
#   vs slow core   t1(slow core) / t2
#
# First it prints the machine's state: bench_kernels' cache-line hand-off between the cores and
# each core's load latency through 256 KiB to 2 MiB (machine/pointer_chase): on this project's
# VM one core at times holds only half the second-level cache of the other.
#
# Usage: bench/thread_speedup.sh [WORKDIR]         (default build/peers-work)
# Environment: SCENE [settle] or drum, N [10000] particles (settle: box packing of
#   ../shared/peers/gen_packing.py; drum: the bed drum$N_bed.data and drum$N.geom that
#   bench/compare_peers.sh's LAMMPS run leaves in WORKDIR), ROUNDS [3], STEPS [15000 settle,
#   8000 drum], BUILD [build], PEERS [../shared/peers]. Needs taskset and two cores.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
PEERS="${PEERS:-$here/../shared/peers}"
WORK="${1:-$here/build/peers-work}"
N="${N:-10000}"
ROUNDS="${ROUNDS:-3}"
SCENE="${SCENE:-settle}"
BUILD="${BUILD:-$here/build}"
command -v taskset > /dev/null || { echo "taskset not found (util-linux)"; exit 2; }
mkdir -p "$WORK"
case "$SCENE" in
  settle)
    STEPS="${STEPS:-15000}"
    data="$WORK/box$N.data"
    [ -s "$data" ] || python3 "$PEERS/gen_packing.py" box "$N" "$data" > /dev/null
    run=("$BUILD/examples/settle" --data "$data" --steps "$STEPS") ;;
  drum)
    STEPS="${STEPS:-8000}"
    geom="$WORK/drum$N.geom"
    [ -s "$WORK/drum${N}_bed.data" ] && [ -s "$geom" ] || {
      echo "no drum bed in $WORK: run SCENES=drum${N%000}k bench/compare_peers.sh $WORK first"; exit 2; }
    . "$here/bench/common.sh"
    run=("$BUILD/examples/drum" --data "$WORK/drum${N}_bed.data" --drum-radius "$(geom_value "$geom" rdrum)"
         --ylo "$(geom_value "$geom" ylo)" --yhi "$(geom_value "$geom" yhi)" --steps "$STEPS" --period 3.0) ;;
  *) echo "SCENE must be settle or drum, not '$SCENE'"; exit 2 ;;
esac
[ -x "$BUILD/bench/bench_kernels" ] && "$BUILD/bench/bench_kernels" --benchmark_filter=machine 2>/dev/null |
  awk '/^machine/ {print "# " $1, $NF}'
echo "# $SCENE, $N particles, $STEPS steps"
field() { python3 -c "import json,sys; print(json.loads(sys.argv[1])[sys.argv[2]])" "$1" "$2"; }
printf '%-6s %-9s %-9s %-9s %-9s | %-28s | %-28s\n' round t1_core0 t1_core1 t2_fixed t2_meas \
  "fixed: fast/capacity/slow" "measured: fast/capacity/slow"
for r in $(seq 1 "$ROUNDS"); do
  a=$(field "$(taskset -c 0 "${run[@]}")" loop_seconds)
  b=$(field "$(taskset -c 1 "${run[@]}")" loop_seconds)
  f=$(field "$("${run[@]}" --threads 2 --balance fixed)" loop_seconds)
  m=$(field "$("${run[@]}" --threads 2 --balance measured)" loop_seconds)
  python3 - "$r" "$a" "$b" "$f" "$m" <<'PY'
import sys
r, a, b, f, m = sys.argv[1], *map(float, sys.argv[2:])
fast, slow = min(a, b), max(a, b)
cap = 1.0 / (1.0 / a + 1.0 / b)
s = lambda t: f"{fast / t:.2f} / {2 * cap / t:.2f} / {slow / t:.2f}"
print(f"{r:<6} {a:<9.3f} {b:<9.3f} {f:<9.3f} {m:<9.3f} | {s(f):<28} | {s(m):<28}")
PY
done
