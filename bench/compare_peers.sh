#!/usr/bin/env bash
# Runs wetdem and the peer DEM codes (LAMMPS, LIGGGHTS) on the same packings, interleaved, and
# prints particle-steps/s, end states and the speed ratios from the same run.
#
# Usage: bench/compare_peers.sh [WORKDIR]          (default build/peers-work)
# Environment (defaults in brackets):
#   PEERS    [../shared/peers next to the repository]  the peers' scenes and run_baselines.sh
#   SCENES   ["settle10k settle100k drum10k"]
#   CODES    ["lammps liggghts"]   (empty: wetdem only, on inputs already in WORKDIR)
#   REPEATS  [3]       interleaved repetitions: peer, peer, wetdem, then the next repetition
#   THREADS  [1]       wetdem threads (the peers run one MPI process)
#   BUILD    [build]   wetdem build folder (examples/settle and examples/drum)
#   PRECISION [double]
#   BALANCE  [fixed]   wetdem's split of the contact passes over the threads (fixed|measured)
#   DRUM_WALLS ["analytic mesh"]  wetdem's drum walls: the analytic cylinder and caps (as LAMMPS),
#              and the peers' STL drum (as LIGGGHTS: gen_drum_stl.py), reported as drum10k-mesh
#   CPU      [unset]   run every code (peers and wetdem) under taskset -c CPU: on a virtual machine
#              whose cores differ in speed (bench/thread_speedup.sh prints each core's load
#              latency) an unpinned one-thread run lands on either, and the ratios mix the two
# Needs lmp, liggghts, python3 (apt-get install lammps liggghts) and a Release build.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
PEERS="${PEERS:-$here/../shared/peers}"
WORK="${1:-$here/build/peers-work}"
SCENES="${SCENES:-settle10k settle100k drum10k}"
CODES="${CODES-lammps liggghts}"
REPEATS="${REPEATS:-3}"
THREADS="${THREADS:-1}"
BUILD="${BUILD:-$here/build}"
PRECISION="${PRECISION:-double}"
BALANCE="${BALANCE:-fixed}"
DRUM_WALLS="${DRUM_WALLS:-analytic mesh}"
. "$here/bench/common.sh"
pin_command "${CPU:-}"
mkdir -p "$WORK"
WORK="$(cd "$WORK" && pwd)"
[ -x "$PEERS/run_baselines.sh" ] || { echo "no peer scenes at $PEERS (set PEERS)"; exit 2; }
for exe in settle drum; do
  [ -x "$BUILD/examples/$exe" ] || { echo "build $BUILD/examples/$exe first (cmake --build $BUILD)"; exit 2; }
done
out="$WORK/wetdem.tsv"
[ -s "$out" ] || printf 'scene\trun\tthreads\tprecision\tpsps\tke\tcontacts\n' > "$out"

last_thermo() {  # log code -> "ke contacts" from the last thermo line
  awk '/^ *Step|^ *step/ {h=1; next} h && NF>=5 && $1 ~ /^[0-9]+$/ {ke=$3; c=$4} END {print ke, c}' "$1"
}

for rep in $(seq 1 "$REPEATS"); do
  for scene in $SCENES; do
    n="${scene#settle}"; n="${n#drum}"; n="${n/k/000}"
    if [ -n "$CODES" ]; then
      CODES="$CODES" SCENES="$scene" NPS=1 REPEATS=1 FIRST_RUN="$rep" \
        "${pin[@]}" "$PEERS/run_baselines.sh" "$WORK" > "$WORK/peers_${scene}_run$rep.txt"
    else
      # no peers: make the inputs the way run_baselines.sh does
      case "$scene" in
        settle*) [ -s "$WORK/box$n.data" ] || python3 "$PEERS/gen_packing.py" box "$n" "$WORK/box$n.data" > "$WORK/box$n.geom" ;;
        drum*) [ -s "$WORK/drum${n}_bed.data" ] || { echo "drum bed needs a LAMMPS run (set CODES)"; exit 2; } ;;
      esac
    fi
    variants="plain"
    case "$scene" in drum*) variants="$DRUM_WALLS" ;; esac
    for v in $variants; do
      name="$scene"
      case "$scene" in
        settle*) json=$("${pin[@]}" "$BUILD/examples/settle" --data "$WORK/box$n.data" --threads "$THREADS" --precision "$PRECISION" --balance "$BALANCE") ;;
        drum*) rd=$(geom_value "$WORK/drum$n.geom" rdrum)
               ylo=$(geom_value "$WORK/drum$n.geom" ylo)
               yhi=$(geom_value "$WORK/drum$n.geom" yhi)
               mesh=()
               if [ "$v" = mesh ]; then
                 [ -s "$WORK/drum$n.stl" ] || python3 "$PEERS/gen_drum_stl.py" "$rd" "$ylo" "$yhi" "$WORK/drum$n.stl" > /dev/null
                 mesh=(--stl "$WORK/drum$n.stl"); name="$scene-mesh"
               fi
               json=$("${pin[@]}" "$BUILD/examples/drum" --data "$WORK/drum${n}_bed.data" --drum-radius "$rd" --ylo "$ylo" \
                      --yhi "$yhi" --steps 20000 --period 3.0 --threads "$THREADS" --precision "$PRECISION" --balance "$BALANCE" "${mesh[@]}") ;;
      esac
      echo "$json" > "$WORK/wetdem_${name}_run$rep.json"
      python3 - "$json" "$name" "$rep" "$THREADS" "$PRECISION" >> "$out" <<'PY'
import json, sys
d = json.loads(sys.argv[1])
print("\t".join([sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5], "%.6g" % d["particle_steps_per_second"],
                 "%.6g" % d["kinetic_energy"], "%.6g" % d["mean_contacts"]]))
PY
      echo "# run $rep $name: wetdem $(echo "$json" | python3 -c 'import json,sys; d=json.load(sys.stdin); print("%.3g psps" % d["particle_steps_per_second"], "time shares", d.get("time_shares", ""))')" >&2
    done
  done
done

# end states of the peers from their logs
states="$WORK/peer_states.tsv"
printf 'code\tscene\trun\tke\tcontacts\n' > "$states"
for f in "$WORK"/logs/*_np1_run*.screen; do
  [ -e "$f" ] || continue
  b=$(basename "$f" .screen); code=${b%%_*}; rest=${b#*_}; scene=${rest%%_*}; run=${b##*_run}
  read -r ke c < <(last_thermo "$f")
  printf '%s\t%s\t%s\t%s\t%s\n' "$code" "$scene" "$run" "$ke" "$c" >> "$states"
done

python3 - "$WORK/results.tsv" "$out" "$states" "$THREADS" <<'PY'
import csv, statistics as st, sys, os
peer_rows = list(csv.DictReader(open(sys.argv[1]), delimiter="\t")) if os.path.exists(sys.argv[1]) else []
ours = list(csv.DictReader(open(sys.argv[2]), delimiter="\t"))
states = list(csv.DictReader(open(sys.argv[3]), delimiter="\t"))
threads = sys.argv[4]
scenes = sorted({r["scene"] for r in ours})
print("| scene | code | runs | median particle-steps/s | kinetic energy (J) | contacts/particle | wetdem speed-up (median of per-run ratios) |")
print("|---|---|---|---|---|---|---|")
for sc in scenes:
    mine = {r["run"]: float(r["psps"]) for r in ours if r["scene"] == sc and r["threads"] == threads}
    ke = [float(r["ke"]) for r in ours if r["scene"] == sc and r["threads"] == threads]
    cc = [float(r["contacts"]) for r in ours if r["scene"] == sc and r["threads"] == threads]
    print(f"| {sc} | wetdem ({threads} thread{'s' if threads != '1' else ''}) | {len(mine)} | {st.median(mine.values()):.3g} | "
          f"{st.median(ke):.4g} | {st.median(cc):.4g} | |")
    for code in ("lammps", "liggghts"):
        # drum10k-mesh is wetdem's mesh drum: against the peers' drum10k (LIGGGHTS turns the same STL)
        rows = [r for r in peer_rows if r["scene"] == sc.split("-")[0] and r["code"] == code and r["np"] == "1"]
        if not rows:
            continue
        theirs = {r["run"]: float(r["psps"]) for r in rows}
        ratios = [mine[k] / theirs[k] for k in theirs if k in mine] or [float("nan")]
        s = [r for r in states if r["scene"] == sc.split("-")[0] and r["code"] == code and r["ke"] and r["contacts"]]
        ske = st.median(float(r["ke"]) for r in s) if s else float("nan")
        sc_ = st.median(float(r["contacts"]) for r in s) if s else float("nan")
        print(f"| {sc} | {code} | {len(theirs)} | {st.median(theirs.values()):.3g} | {ske:.4g} | {sc_:.4g} | "
              f"{st.median(ratios):.2f} ({min(ratios):.2f}-{max(ratios):.2f}) |")
PY
