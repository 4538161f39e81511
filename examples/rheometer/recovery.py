#!/usr/bin/env python3
"""Calibrated layer contacts against the wanted Bingham parameters, on an ensemble of packings
(docs/rheometer.md). At 1 728 grains and strain 6 one packing's fit scatters by about 5 % in the
yield stress and 10 % in the plastic viscosity, so the unit here is the mean flow curve of several
packings (the same rates, the mean stress per rate) and its straight-line fit.

usage: recovery.py RHEOMETER [--seeds 1,2,3,4,5,6] [--jobs 2]
                   [--contact-yield-stress 87.68] [--contact-plastic-viscosity 0.035]
                   [--calibrate-seeds 1001,1002,... --calibration-runs 4]
                   [--box 12] [--strain 6] [--regularisation 0.2] [--json FILE]

Without --calibrate-seeds: shears the packings --seeds with the given contacts, prints each fit
and the fit of their mean flow curve. With it: first Broyden steps on the map from the contacts'
(tau0_c, mu_c) to the fit of the mean flow curve of the calibration packings, starting from the
given contacts (the step as in the rheometer's --calibrate: relative variables, the proportional
Jacobian first, halved while it would leave the contacts positive), then the measurement on
--seeds (packings the calibration did not see) with the last step's contacts. Each rheometer
run is one process on one thread; --jobs of them run side by side. --json writes the result."""
import argparse
import json
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor


def fit(rates, stress):
    """Least squares tau = tau0 + mu_p rate."""
    n = len(rates)
    sx, sy = sum(rates), sum(stress)
    sxx, sxy = sum(r * r for r in rates), sum(r * t for r, t in zip(rates, stress))
    mu = (n * sxy - sx * sy) / (n * sxx - sx * sx)
    return (sy - mu * sx) / n, mu


def ensemble(a, seeds, tau0_c, mu_c):
    """The rheometer on each packing with contacts (tau0_c, mu_c): per-packing results and the
    mean flow curve with its fit."""
    def run(seed):
        cmd = [a.rheometer, "--films", "layer", "--box", a.box, "--strain", a.strain, "--regularisation",
               a.regularisation, "--seed", str(seed), "--threads", "1", "--contact-yield-stress", repr(tau0_c),
               "--contact-plastic-viscosity", repr(mu_c)] + a.extra
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"seed {seed}: {' '.join(cmd)}\n{p.stderr}")
        return seed, json.loads(p.stdout)

    with ThreadPoolExecutor(a.jobs) as pool:
        results = list(pool.map(run, seeds))
    rates = results[0][1]["rate_of_point"]
    for seed, out in results:
        if out["rate_of_point"] != rates or out["creeping_rates"]:
            sys.exit(f"seed {seed}: points at {out['rate_of_point']} (creeping {out['creeping_rates']}), not {rates}")
    mean = [sum(out["shear_stress"][q] for _, out in results) / len(results) for q in range(len(rates))]
    tau0, mu = fit(rates, mean)
    return {"seeds": list(seeds), "contact_yield_stress": tau0_c, "contact_plastic_viscosity": mu_c,
            "rates": rates, "mean_shear_stress": mean, "yield_stress": tau0, "plastic_viscosity": mu,
            "packings": [{"seed": s, "shear_stress": o["shear_stress"], "shear_stress_error": o["shear_stress_error"],
                          "yield_stress": o["yield_stress"], "plastic_viscosity": o["plastic_viscosity"],
                          "seconds": o["seconds"]} for s, o in results],
            "wanted_yield_stress": results[0][1]["wanted_yield_stress"],
            "wanted_plastic_viscosity": results[0][1]["wanted_plastic_viscosity"]}


def report(title, e):
    t0, m0 = e["wanted_yield_stress"], e["wanted_plastic_viscosity"]
    print(f"{title}: contacts {e['contact_yield_stress']:.6g} Pa, {e['contact_plastic_viscosity']:.6g} Pa s")
    for p in e["packings"]:
        print(f"  seed {p['seed']}: stress {', '.join(f'{t:.2f}' for t in p['shear_stress'])} Pa; yield stress "
              f"{p['yield_stress']:.2f} Pa ({100 * (p['yield_stress'] / t0 - 1):+.1f} %), plastic viscosity "
              f"{p['plastic_viscosity']:.3f} Pa s ({100 * (p['plastic_viscosity'] / m0 - 1):+.1f} %), {p['seconds']:.0f} s")
    print(f"  mean flow curve {', '.join(f'{t:.2f}' for t in e['mean_shear_stress'])} Pa: yield stress "
          f"{e['yield_stress']:.2f} Pa ({100 * (e['yield_stress'] / t0 - 1):+.1f} %), plastic viscosity "
          f"{e['plastic_viscosity']:.3f} Pa s ({100 * (e['plastic_viscosity'] / m0 - 1):+.1f} %)", flush=True)


def calibrate(a):
    """Broyden's method on the ensemble's map, relative variables x = contacts / start and
    y = fit / wanted, the wanted y = (1, 1)."""
    seeds = [int(s) for s in a.calibrate_seeds.split(",")]
    t_start, m_start = float(a.contact_yield_stress), float(a.contact_plastic_viscosity)
    x, x_last, y, J = [1.0, 1.0], None, None, None
    runs = []
    for run in range(a.calibration_runs):
        e = ensemble(a, seeds, x[0] * t_start, x[1] * m_start)
        report(f"calibration run {run + 1}", e)
        runs.append(e)
        y_new = [e["yield_stress"] / e["wanted_yield_stress"], e["plastic_viscosity"] / e["wanted_plastic_viscosity"]]
        if not (y_new[0] > 0 and y_new[1] > 0):
            sys.exit(f"calibration run {run + 1}: the fit {y_new} is not a Bingham line")
        if J is None:
            J = [[y_new[0] / x[0], 0.0], [0.0, y_new[1] / x[1]]]  # proportional
        else:  # J += (dy - J dx) dx^T / |dx|^2
            dx = [x[0] - x_last[0], x[1] - x_last[1]]
            dy = [y_new[0] - y[0], y_new[1] - y[1]]
            n2 = dx[0] ** 2 + dx[1] ** 2
            res = [dy[r] - J[r][0] * dx[0] - J[r][1] * dx[1] for r in range(2)]
            J = [[J[r][c] + res[r] * dx[c] / n2 for c in range(2)] for r in range(2)]
        y = y_new
        det = J[0][0] * J[1][1] - J[0][1] * J[1][0]
        if det == 0:
            sys.exit(f"calibration: singular Jacobian after run {run + 1}")
        b = [1.0 - y[0], 1.0 - y[1]]
        step = [(J[1][1] * b[0] - J[0][1] * b[1]) / det, (J[0][0] * b[1] - J[1][0] * b[0]) / det]
        while not min(x[0] + step[0], x[1] + step[1]) > 0.05 * min(x):
            step = [0.5 * s for s in step]
        x_last = x
        x = [x[0] + step[0], x[1] + step[1]]
    return x[0] * t_start, x[1] * m_start, runs


ap = argparse.ArgumentParser()
ap.add_argument("rheometer")
ap.add_argument("--seeds", default="1,2,3,4,5,6")
ap.add_argument("--jobs", type=int, default=2)
ap.add_argument("--contact-yield-stress", default="87.68")
ap.add_argument("--contact-plastic-viscosity", default="0.035")
ap.add_argument("--calibrate-seeds", default="")
ap.add_argument("--calibration-runs", type=int, default=4)
ap.add_argument("--box", default="12")
ap.add_argument("--strain", default="6")
ap.add_argument("--regularisation", default="0.2")
ap.add_argument("--json", default="")
a, a.extra = ap.parse_known_args()  # other flags go to the rheometer as they are

calibration = []
tau0_c, mu_c = float(a.contact_yield_stress), float(a.contact_plastic_viscosity)
if a.calibrate_seeds:
    tau0_c, mu_c, calibration = calibrate(a)
    print(f"calibrated contacts: yield stress {tau0_c!r} Pa, plastic viscosity {mu_c!r} Pa s", flush=True)
measured = ensemble(a, [int(s) for s in a.seeds.split(",")], tau0_c, mu_c)
report("measured", measured)
if a.json:
    with open(a.json, "w") as f:
        json.dump({"calibration": calibration, "measured": measured}, f, indent=1)
