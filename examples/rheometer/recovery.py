#!/usr/bin/env python3
"""How well calibrated layer contacts recover the wanted Bingham parameters on packings the
calibration did not see (docs/rheometer.md). A measurement, not a test: at 1 728 grains and
strain 6 one packing's fit scatters by about 10 % in the plastic viscosity, so a single run
cannot decide a 10 % criterion; this runs several packings side by side and reports each fit
and the fit of their mean flow curve.

usage: recovery.py RHEOMETER [--seeds 3,4,5] [--jobs 2] [--contact-yield-stress 87.68]
                   [--contact-plastic-viscosity 0.035] [--box 12] [--strain 6]
The default contacts come from
    rheometer --films layer --box 12 --strain 6 --regularisation 0.2 --calibrate --calibration-runs 5
on packing 1001 (seed 1). Each run takes 3-5 minutes on one core."""
import argparse
import json
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

ap = argparse.ArgumentParser()
ap.add_argument("rheometer")
ap.add_argument("--seeds", default="3,4,5")
ap.add_argument("--jobs", type=int, default=2)
ap.add_argument("--contact-yield-stress", default="87.68")
ap.add_argument("--contact-plastic-viscosity", default="0.035")
ap.add_argument("--box", default="12")
ap.add_argument("--strain", default="6")
a = ap.parse_args()


def run(seed):
    cmd = [a.rheometer, "--films", "layer", "--box", a.box, "--strain", a.strain, "--regularisation", "0.2",
           "--seed", seed, "--contact-yield-stress", a.contact_yield_stress,
           "--contact-plastic-viscosity", a.contact_plastic_viscosity]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"seed {seed}: {p.stderr}")
    return seed, json.loads(p.stdout)


with ThreadPoolExecutor(a.jobs) as pool:
    results = list(pool.map(run, a.seeds.split(",")))
rates = results[0][1]["rate_of_point"]
mean = [0.0] * len(rates)
for seed, out in results:
    if out["rate_of_point"] != rates:
        sys.exit(f"seed {seed}: points at {out['rate_of_point']}, not {rates}")
    print(f"seed {seed}: stress {', '.join(f'{t:.2f}' for t in out['shear_stress'])} Pa; "
          f"yield stress {out['yield_stress']:.2f} Pa ({100 * out['yield_stress_error']:+.1f} %), "
          f"plastic viscosity {out['plastic_viscosity']:.3f} Pa s ({100 * out['plastic_viscosity_error']:+.1f} %)")
    mean = [m + t / len(results) for m, t in zip(mean, out["shear_stress"])]
n = len(rates)
sx, sy = sum(rates), sum(mean)
sxx, sxy = sum(r * r for r in rates), sum(r * t for r, t in zip(rates, mean))
mu = (n * sxy - sx * sy) / (n * sxx - sx * sx)
tau0 = (sy - mu * sx) / n
want = results[0][1]
print(f"mean flow curve {', '.join(f'{t:.2f}' for t in mean)} Pa: yield stress {tau0:.2f} Pa "
      f"({100 * (tau0 / want['wanted_yield_stress'] - 1):+.1f} %), plastic viscosity {mu:.3f} Pa s "
      f"({100 * (mu / want['wanted_plastic_viscosity'] - 1):+.1f} %)")
