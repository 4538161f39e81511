# Shared by the bench scripts (sourced, not run).

# pin_command CPU: sets the array `pin` to (taskset -c CPU), or to () when CPU is empty; every
# command run as "${pin[@]}" cmd ... is then bound to that core.
pin_command() {
  pin=()
  [ -n "$1" ] || return 0
  command -v taskset > /dev/null || { echo "CPU=$1 needs taskset (util-linux)"; exit 2; }
  pin=(taskset -c "$1")
}

# geom_value FILE KEY: the value of KEY in a .geom file of ../shared/peers/run_baselines.sh
# ("rdrum 0.04" lines).
geom_value() { awk -v k="$2" '$1 == k {print $2}' "$1"; }
