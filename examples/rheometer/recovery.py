#!/usr/bin/env python3
"""Calibrated layer contacts against the wanted Bingham parameters, on an ensemble of packings
(docs/rheometer.md). At 1 728 grains one packing's fit scatters by about 4 % in the yield stress
and 6.5 % in the plastic viscosity (strains 6, 6, 24 at rates 5, 10, 20), so the unit here is the
mean flow curve of several packings (the same rates, the mean stress per rate) and its
straight-line fit.

usage: recovery.py RHEOMETER [--seeds 1,2,3,4,5,6] [--jobs 2]
                   [--contact-yield-stress 87.68] [--contact-plastic-viscosity 0.035]
                   [--calibrate-seeds 1001,1002,... --calibration-runs 4 [--jacobian-steps=-0.1,3]]
                   [--box 12] [--strains 6,6,24 | --strains '' --strain 6] [--time-step-safety 0.9]
                   [--regularisation 0.2] [--cache DIR] [--json FILE]

Without --calibrate-seeds: shears the packings --seeds with the given contacts, prints each fit
and the fit of their mean flow curve. With it: first a calibration on the mean flow curve of the
calibration packings, starting from the given contacts, then the measurement on --seeds
(packings the calibration did not see) with the calibrated contacts. The calibration works in
relative variables x = contacts / start, y = fit / wanted:
- without --jacobian-steps, Broyden steps as in the rheometer's --calibrate (the proportional
  Jacobian first);
- with --jacobian-steps=D0,D1, the first three runs are x = (1, 1), (1 + D0, 1) and (1, 1 + D1)
  (finite differences), and each later run and the result are where the least-squares plane
  through all runs so far meets y = (1, 1), stepping from the run closest to it.
A step is halved while it would leave the contacts positive. Each rheometer run is one process
on one thread; --jobs of them run side by side. A run is deterministic, so --cache DIR keeps
each run's JSON under a key of its flags and the binary's size and time stamp, and reuses it.
--json writes the result. Other flags go to the rheometer as they are."""
import argparse
import hashlib
import json
import os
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
               "--contact-plastic-viscosity", repr(mu_c), "--time-step-safety", a.time_step_safety]
        cmd += (["--strains", a.strains] if a.strains else []) + a.extra
        path = None
        if a.cache:  # a run is deterministic: the same binary and flags give the same JSON
            st = os.stat(a.rheometer)
            key = hashlib.sha1(repr((cmd[1:], st.st_size, st.st_mtime_ns)).encode()).hexdigest()
            path = os.path.join(a.cache, key + ".json")
            if os.path.exists(path):
                with open(path) as f:
                    return seed, json.load(f)
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"seed {seed}: {' '.join(cmd)}\n{p.stderr}")
        if path:
            os.makedirs(a.cache, exist_ok=True)
            with open(path, "w") as f:
                f.write(p.stdout)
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
            "rates": rates, "strains": results[0][1]["strains"], "time_step_safety": float(a.time_step_safety),
            "mean_shear_stress": mean, "yield_stress": tau0, "plastic_viscosity": mu,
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


def solve3(A, b):
    """Gaussian elimination with partial pivoting for a 3 x 3 system."""
    M = [row[:] + [v] for row, v in zip(A, b)]
    for c in range(3):
        p = max(range(c, 3), key=lambda r: abs(M[r][c]))
        if M[p][c] == 0:
            return None
        M[c], M[p] = M[p], M[c]
        for r in range(c + 1, 3):
            f = M[r][c] / M[c][c]
            M[r] = [u - f * v for u, v in zip(M[r], M[c])]
    z = [0.0, 0.0, 0.0]
    for r in (2, 1, 0):
        z[r] = (M[r][3] - sum(M[r][k] * z[k] for k in range(r + 1, 3))) / M[r][r]
    return z


def plane(evals):
    """Least-squares plane y_r = c_r + J_r . x through the evaluated (x, y): (c, J), or None."""
    A = [[0.0] * 3 for _ in range(3)]
    for x, _ in evals:
        v = [1.0, x[0], x[1]]
        for i in range(3):
            for k in range(3):
                A[i][k] += v[i] * v[k]
    coef = []
    for r in range(2):
        b = [0.0] * 3
        for x, y in evals:
            for i, v in enumerate((1.0, x[0], x[1])):
                b[i] += v * y[r]
        z = solve3(A, b)
        if z is None:
            return None
        coef.append(z)
    return [coef[0][0], coef[1][0]], [[coef[0][1], coef[0][2]], [coef[1][1], coef[1][2]]]


def calibrate(a):
    """Relative variables x = contacts / start and y = fit / wanted; the wanted y = (1, 1).
    Without --jacobian-steps: Broyden's method, the proportional Jacobian first. With it: the first
    three runs are the start and one step in each contact parameter (finite differences), and every
    later point is where the least-squares plane through all runs so far meets the wanted pair."""
    seeds = [int(s) for s in a.calibrate_seeds.split(",")]
    t_start, m_start = float(a.contact_yield_stress), float(a.contact_plastic_viscosity)
    runs, evals = [], []

    def evaluate(x):
        e = ensemble(a, seeds, x[0] * t_start, x[1] * m_start)
        report(f"calibration run {len(runs) + 1}", e)
        runs.append(e)
        y = [e["yield_stress"] / e["wanted_yield_stress"], e["plastic_viscosity"] / e["wanted_plastic_viscosity"]]
        if not (y[0] > 0 and y[1] > 0):
            sys.exit(f"calibration run {len(runs)}: the fit {y} is not a Bingham line")
        evals.append((list(x), y))
        return y

    def step_to(x, step):  # halved while it would leave the contacts positive
        while not min(x[0] + step[0], x[1] + step[1]) > 0.05 * min(x):
            step = [0.5 * s for s in step]
        return [x[0] + step[0], x[1] + step[1]]

    def newton(x, y, J):
        det = J[0][0] * J[1][1] - J[0][1] * J[1][0]
        if det == 0:
            sys.exit(f"calibration: singular Jacobian after run {len(runs)}")
        b = [1.0 - y[0], 1.0 - y[1]]
        return step_to(x, [(J[1][1] * b[0] - J[0][1] * b[1]) / det, (J[0][0] * b[1] - J[1][0] * b[0]) / det])

    if a.jacobian_steps:
        d = [float(v) for v in a.jacobian_steps.split(",")]
        if len(d) != 2 or d[0] == 0 or d[1] == 0 or min(1 + d[0], 1 + d[1]) <= 0:
            sys.exit(f"--jacobian-steps expects two non-zero relative steps above -1, got {a.jacobian_steps}")
        if a.calibration_runs < 3:
            sys.exit("--jacobian-steps needs --calibration-runs 3 or more")
        for x in ([1.0, 1.0], [1.0 + d[0], 1.0], [1.0, 1.0 + d[1]]):
            evaluate(x)
        while True:
            fitted = plane(evals)
            if fitted is None:
                sys.exit("calibration: the runs do not span a plane")
            c, J = fitted
            best = min(evals, key=lambda e: (e[1][0] - 1) ** 2 + (e[1][1] - 1) ** 2)[0]
            y_best = [c[r] + J[r][0] * best[0] + J[r][1] * best[1] for r in range(2)]  # on the plane
            print(f"  plane: y = ({c[0]:.4f}, {c[1]:.4f}) + [[{J[0][0]:.4f}, {J[0][1]:.4f}], [{J[1][0]:.4f}, "
                  f"{J[1][1]:.4f}]] x", flush=True)
            x = newton(best, y_best, J)
            if len(runs) == a.calibration_runs:
                return x[0] * t_start, x[1] * m_start, runs
            evaluate(x)

    x, x_last, y, J = [1.0, 1.0], None, None, None
    for run in range(a.calibration_runs):
        y_new = evaluate(x)
        if J is None:
            J = [[y_new[0] / x[0], 0.0], [0.0, y_new[1] / x[1]]]  # proportional
        else:  # J += (dy - J dx) dx^T / |dx|^2
            dx = [x[0] - x_last[0], x[1] - x_last[1]]
            dy = [y_new[0] - y[0], y_new[1] - y[1]]
            n2 = dx[0] ** 2 + dx[1] ** 2
            res = [dy[r] - J[r][0] * dx[0] - J[r][1] * dx[1] for r in range(2)]
            J = [[J[r][c] + res[r] * dx[c] / n2 for c in range(2)] for r in range(2)]
        y = y_new
        x_last = x
        x = newton(x, y, J)
    return x[0] * t_start, x[1] * m_start, runs


ap = argparse.ArgumentParser()
ap.add_argument("rheometer")
ap.add_argument("--seeds", default="1,2,3,4,5,6")
ap.add_argument("--jobs", type=int, default=2)
ap.add_argument("--contact-yield-stress", default="87.68")
ap.add_argument("--contact-plastic-viscosity", default="0.035")
ap.add_argument("--calibrate-seeds", default="")
ap.add_argument("--calibration-runs", type=int, default=4)
ap.add_argument("--jacobian-steps", default="")
ap.add_argument("--box", default="12")
ap.add_argument("--strain", default="6")
ap.add_argument("--strains", default="6,6,24")
ap.add_argument("--time-step-safety", default="0.9")
ap.add_argument("--regularisation", default="0.2")
ap.add_argument("--json", default="")
ap.add_argument("--cache", default="")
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
