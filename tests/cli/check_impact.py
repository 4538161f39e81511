#!/usr/bin/env python3
"""The impact CLI's contract: flags, JSON keys, analytic Hertz values (computed here), errors."""
import json
import math
import subprocess
import sys

exe = sys.argv[1]
KEYS = ["contact_duration", "max_overlap", "max_normal_force", "restitution",
        "rebound_vn", "rebound_vt", "rebound_omega", "steps"]


def run(*args, ok=True):
    p = subprocess.run([exe, *map(str, args)], capture_output=True, text=True)
    if ok and p.returncode != 0:
        sys.exit(f"impact {' '.join(map(str, args))} failed: {p.stderr}")
    return p


def hertz(m_eff, r_eff, e_star, v):
    d = (15 * m_eff * v * v / (16 * e_star * math.sqrt(r_eff))) ** 0.4
    return d, 4 / 3 * e_star * math.sqrt(r_eff) * d ** 1.5, 2.943275 * d / v


failures = []
# two glass spheres (Chung & Ooi test 1): E* = E / (2 (1 - nu^2)), R* = R/2, m* = m/2
E, nu, rho, R, v = 4.8e10, 0.2, 2800, 0.01, 20.0
for prec in ("double", "float"):
    out = json.loads(run("--law", "hertz", "--r1", R, "--r2", R, "--density", rho, "--youngs", E,
                         "--poisson", nu, "--restitution", 1, "--vn", v, "--precision", prec).stdout)
    missing = [k for k in KEYS if k not in out]
    if missing:
        failures.append(f"missing keys {missing}")
    m = rho * 4 / 3 * math.pi * R ** 3
    d, f, t = hertz(m / 2, R / 2, E / (2 * (1 - nu * nu)), v)
    for key, ref in (("max_overlap", d), ("max_normal_force", f), ("contact_duration", t)):
        err = abs(out[key] / ref - 1)
        print(f"{prec} {key}: {out[key]:.6g} analytic {ref:.6g} error {err:.2e}")
        if err > 5e-3:
            failures.append(f"{prec} {key} off by {err:.2e}")
    if abs(out["restitution"] - 1) > 1e-3:
        failures.append(f"elastic restitution {out['restitution']}")

# wall impact with friction: gross sliding, vt' = vt - mu (1+e) vn
out = json.loads(run("--r1", 0.005, "--r2", "wall", "--vn", 1, "--vt", 5, "--friction", 0.2,
                     "--restitution", 0.7, "--youngs", 1e9).stdout)
e = out["restitution"]
ref_vt = 5 - 0.2 * (1 + e) * 1
ref_w = -2.5 * 0.2 * (1 + e) * 1 / 0.005
print(f"sliding: vt {out['rebound_vt']:.6g} ({ref_vt:.6g}), omega {out['rebound_omega']:.6g} ({ref_w:.6g})")
if abs(out["rebound_vt"] / ref_vt - 1) > 0.01 or abs(out["rebound_omega"] / ref_w - 1) > 0.01:
    failures.append("gross sliding relations")
if abs(e / 0.7 - 1) > 0.01:
    failures.append(f"restitution {e} for 0.7")

# linear law: needs --stiffness; the contact lasts pi sqrt(m*/k) when elastic
p = run("--law", "linear", "--vn", 1, ok=False)
if p.returncode == 0 or "stiffness" not in p.stderr:
    failures.append("--law linear without --stiffness must fail naming --stiffness")
k, r1 = 1e5, 0.01
out = json.loads(run("--law", "linear", "--stiffness", k, "--r1", r1, "--vn", 1, "--density", 2500).stdout)
m = 2500 * 4 / 3 * math.pi * r1 ** 3
tc = math.pi * math.sqrt(m / k)
print(f"linear: duration {out['contact_duration']:.6g} analytic {tc:.6g}")
if abs(out["contact_duration"] / tc - 1) > 5e-3:
    failures.append("linear contact duration")

# bad input: named in the message, non-zero exit
for args, word in ((["--vn", 1, "--restitution", 1.5], "restitution"),
                   (["--vn", 1, "--r1", -1], "radius"),
                   (["--vn", 1, "--poisson", 0.7], "poisson_ratio"),
                   (["--vn", 1, "--dt", 1.0], "time_step"),
                   (["--vn", 1, "--bogus", 1], "bogus")):
    p = run(*args, ok=False)
    if p.returncode == 0 or word not in p.stderr:
        failures.append(f"{args}: expected an error naming {word}, got rc={p.returncode} {p.stderr!r}")
if run("--help").returncode != 0 or "contact_duration" not in run("--help").stdout:
    failures.append("--help must document the JSON keys")

if failures:
    sys.exit("FAILED: " + "; ".join(failures))
print("impact CLI: all checks passed")
