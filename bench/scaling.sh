#!/usr/bin/env bash
# Cost growth 1e3..1e6 particles, one process per size and repetition: particle-steps/s (the
# median of the repetitions, and their range) and peak memory per particle (Markdown table).
# Usage: bench/scaling.sh [BUILD] (default build)
# Environment: REPEATS [3] processes per size; CPU [unset] runs each under taskset -c CPU (on a
#   virtual machine whose cores differ, bench/thread_speedup.sh prints each core's state).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
exe="${1:-$here/build}/bench/scaling"
REPEATS="${REPEATS:-3}"
. "$here/bench/common.sh"
pin_command "${CPU:-}"
echo "| particles | precision | threads | particle-steps/s (median) | range | peak bytes/particle | contacts/particle |"
echo "|---|---|---|---|---|---|---|"
for prec in double float; do
  for n in 1000 8000 64000 512000 1000000; do
    steps=$(( n >= 500000 ? 30 : (n >= 64000 ? 100 : 400) ))
    runs=()
    for _ in $(seq 1 "$REPEATS"); do
      runs+=("$("${pin[@]}" "$exe" --particles "$n" --steps "$steps" --precision "$prec")")
    done
    python3 - "${runs[@]}" <<'PY'
import json, statistics, sys
d = [json.loads(a) for a in sys.argv[1:]]
p = [x["particle_steps_per_second"] for x in d]
x = d[0]
print(f"| {x['particles']} | {x['precision']} | {x['threads']} | {statistics.median(p):.3g} | "
      f"{min(p):.3g}-{max(p):.3g} | {max(y['peak_bytes_per_particle'] for y in d):.0f} | {x['mean_contacts']:.2f} |")
PY
  done
done
