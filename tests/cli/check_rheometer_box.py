#!/usr/bin/env python3
"""The rheometer's periodic Lees-Edwards box: the suspension shears homogeneously at each imposed
rate (the slope of its velocity profile, measured over the grains, against the rate the images
impose), its xy stress is positive, rises with the rate and is measured with a small standard
error; the JSON keys; a bad --cell is refused by name. It does not check the Bingham parameters:
docs/rheometer.md gives why the compensated contacts miss them."""
import json
import subprocess
import sys

exe = sys.argv[1]
failures = []

p = subprocess.run([exe, "--box", "8", "--strain", "1.5", "--rates", "5,10"], capture_output=True, text=True)
if p.returncode != 0:
    sys.exit(f"rheometer failed: {p.stderr}")
out = json.loads(p.stdout)
for key in ("cell", "rates", "shear_rate", "shear_stress", "shear_stress_error", "rate_of_point", "unyielded_rates",
            "creeping_rates", "yield_stress", "plastic_viscosity", "yield_stress_error", "plastic_viscosity_error",
            "F_tau", "F_mu", "packing", "particles", "steps", "box"):
    if key not in out:
        failures.append(f"missing key {key}")
if out.get("cell") != "lees-edwards":
    failures.append(f"default cell is {out.get('cell')}, not lees-edwards")
if out["rate_of_point"] != [5, 10]:
    failures.append(f"points at rates {out['rate_of_point']}, wanted 5 and 10 (creeping: {out['creeping_rates']})")
for rate, slope, tau, err in zip(out["rate_of_point"], out["shear_rate"], out["shear_stress"], out["shear_stress_error"]):
    print(f"rate {rate}: velocity profile slope {slope:.3f} 1/s, stress {tau:.2f} +- {err:.2f} Pa")
    # homogeneous shear: the grains' mean velocity profile has the imposed slope (no wall slip);
    # 10 %: the profile of 512 grains over 0.75 strain units scatters by a few per cent
    if abs(slope - rate) > 0.1 * rate:
        failures.append(f"rate {rate}: velocity profile slope {slope}, more than 10 % off")
    if not tau > 0:
        failures.append(f"rate {rate}: shear stress {tau} is not positive")
    if not err < 0.1 * tau:
        failures.append(f"rate {rate}: standard error {err} above 10 % of the stress {tau}")
if len(out["shear_stress"]) == 2 and not out["shear_stress"][1] > out["shear_stress"][0]:
    failures.append(f"stress does not rise with the rate: {out['shear_stress']}")

bad = subprocess.run([exe, "--cell", "plate"], capture_output=True, text=True)
if bad.returncode == 0 or "--cell" not in bad.stderr:
    failures.append(f"--cell plate not refused by name: {bad.stderr.strip()}")
for flags, name in ((["--films", "gel"], "--films"), (["--contact-yield-stress", "50"], "--contact-plastic-viscosity"),
                    (["--calibration-runs", "0"], "--calibration-runs")):
    bad = subprocess.run([exe] + flags, capture_output=True, text=True)
    if bad.returncode == 0 or name not in bad.stderr:
        failures.append(f"{' '.join(flags)} not refused by name: {bad.stderr.strip()}")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print("rheometer box: homogeneous shear at the imposed rates")
