#!/usr/bin/env bash
# Cost growth 1e3..1e6 particles, one process per size: particle-steps/s and peak memory per
# particle (Markdown table). Usage: bench/scaling.sh [BUILD] (default build)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
exe="${1:-$here/build}/bench/scaling"
echo "| particles | precision | threads | particle-steps/s | peak bytes/particle | contacts/particle |"
echo "|---|---|---|---|---|---|"
for prec in double float; do
  for n in 1000 8000 64000 512000 1000000; do
    steps=$(( n >= 500000 ? 30 : (n >= 64000 ? 100 : 400) ))
    python3 - "$("$exe" --particles "$n" --steps "$steps" --precision "$prec")" <<'PY'
import json, sys
d = json.loads(sys.argv[1])
print(f"| {d['particles']} | {d['precision']} | {d['threads']} | {d['particle_steps_per_second']:.3g} | "
      f"{d['peak_bytes_per_particle']:.0f} | {d['mean_contacts']:.2f} |")
PY
  done
done
