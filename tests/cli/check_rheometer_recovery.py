#!/usr/bin/env python3
"""The rheometer box recovers the wanted Bingham parameters (tau0 20 Pa, mu_p 1 Pa s) from
contacts calibrated on other packings (docs/rheometer.md, *An ensemble*): film-film layer
contacts, 1 728 grains, rates 5, 10, 20 1/s sheared over strains 6, 6, 24 (the last point, which
fixes most of the slope, sampled longest), the step at 0.9 of the packing's viscous bound. The
contacts were calibrated by examples/rheometer/recovery.py on packings 1001-1012; this shears six
packings the calibration did not see and fits their mean flow curve.

Both parameters must come out within the issue's 10 %. With these strains one packing's fit
scatters by about 4 % in the yield stress and 6.5 % in the plastic viscosity (standard deviations
pooled over the calibration's five runs of twelve packings), so the difference between the mean
of these six and the calibration's mean of twelve has a standard error of about 2 % and 3.3 %:
10 % is five and three standard errors. docs/rheometer.md gives the figures.

usage: check_rheometer_recovery.py RHEOMETER RECOVERY_PY SEEDS CONTACT_TAU0 CONTACT_MU"""
import json
import os
import subprocess
import sys
import tempfile

exe, recovery, seeds, tau0_c, mu_c = sys.argv[1:6]
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "recovery.json")
    p = subprocess.run([sys.executable, recovery, exe, "--seeds", seeds, "--jobs", "2", "--contact-yield-stress", tau0_c,
                        "--contact-plastic-viscosity", mu_c, "--json", out], capture_output=True, text=True)
    print(p.stdout)
    if p.returncode != 0:
        sys.exit(f"recovery.py failed: {p.stderr}")
    with open(out) as f:
        m = json.load(f)["measured"]

failures = []
if m["rates"] != [5, 10, 20] or m["strains"] != [6, 6, 24]:
    failures.append(f"points at {m['rates']} 1/s over strains {m['strains']}, wanted 5, 10 and 20 over 6, 6 and 24")
if m["time_step_safety"] != 0.9:
    failures.append(f"time step at {m['time_step_safety']} of the viscous bound, the calibration's was 0.9")
t0, mu = m["yield_stress"], m["plastic_viscosity"]
e_t0, e_mu = t0 / m["wanted_yield_stress"] - 1, mu / m["wanted_plastic_viscosity"] - 1
n = len(m["packings"])
fits_mu = [q["plastic_viscosity"] for q in m["packings"]]
mean_mu = sum(fits_mu) / n
sd_mu = (sum((x - mean_mu) ** 2 for x in fits_mu) / (n - 1)) ** 0.5
fits_t0 = [q["yield_stress"] for q in m["packings"]]
mean_t0 = sum(fits_t0) / n
sd_t0 = (sum((x - mean_t0) ** 2 for x in fits_t0) / (n - 1)) ** 0.5
print(f"mean of {n}: yield stress {t0:.3f} Pa ({100 * e_t0:+.1f} %), plastic viscosity {mu:.4f} Pa s "
      f"({100 * e_mu:+.1f} %); packing-to-packing scatter {sd_t0:.2f} Pa and {sd_mu:.3f} Pa s")
if not abs(e_t0) < 0.10:
    failures.append(f"yield stress {t0} Pa, {100 * e_t0:+.1f} % from the wanted {m['wanted_yield_stress']} Pa (limit 10 %)")
if not abs(e_mu) < 0.10:
    failures.append(f"plastic viscosity {mu} Pa s, {100 * e_mu:+.1f} % from the wanted {m['wanted_plastic_viscosity']} "
                    "Pa s (limit 10 %)")
for q in m["packings"]:
    if not all(e < 0.1 * t for t, e in zip(q["shear_stress"], q["shear_stress_error"])):
        failures.append(f"seed {q['seed']}: a point's standard error above 10 %: {q['shear_stress_error']}")
if failures:
    print("\n".join(failures))
    sys.exit(1)
