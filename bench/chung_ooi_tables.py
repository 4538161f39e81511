#!/usr/bin/env python3
"""Chung & Ooi (2011) benchmark tables from the impact CLI, as Markdown (docs/validation.md).

  bench/chung_ooi_tables.py build/examples/impact
Analytic references are computed here, independently of the library."""
import json
import math
import subprocess
import sys

exe = sys.argv[1]


def impact(**kw):
    args = [exe]
    for k, v in kw.items():
        args += ["--" + k.replace("_", "-"), str(v)]
    return json.loads(subprocess.check_output(args))


def hertz(m, r, es, v):
    d = (15 * m * v * v / (16 * es * math.sqrt(r))) ** 0.4
    return d, 4 / 3 * es * math.sqrt(r) * d ** 1.5, 2.943275 * d / v


print("### Tests 1 and 2: elastic normal impacts, dt = Tc/50\n")
print("| test | material | quantity | wetdem | analytic | error |\n|---|---|---|---|---|---|")
for test, mat, E, nu, rho, R, v, wall in (
        (1, "glass", 4.8e10, 0.2, 2800, 0.01, 20.0, False), (1, "limestone", 2.0e10, 0.25, 2500, 0.01, 20.0, False),
        (2, "aluminium alloy", 7.0e10, 0.3, 2699, 0.1, 0.2, True), (2, "magnesium alloy", 4.0e10, 0.35, 1800, 0.1, 0.2, True)):
    m = rho * 4 / 3 * math.pi * R ** 3
    if wall:
        out = impact(r1=R, r2="wall", youngs=E, poisson=nu, density=rho, vn=v, wall_youngs=1000 * E)
        es = 1 / ((1 - nu * nu) / E + (1 - nu * nu) / (1000 * E))
        ref = hertz(m, R, es, v)
    else:
        out = impact(r1=R, r2=R, youngs=E, poisson=nu, density=rho, vn=v)
        ref = hertz(m / 2, R / 2, E / (2 * (1 - nu * nu)), v)
    for key, r in zip(("max_overlap", "max_normal_force", "contact_duration"), ref):
        print(f"| {test} | {mat} | {key} | {out[key]:.6g} | {r:.6g} | {out[key] / r - 1:+.2e} |")

print("\n### Test 3: restitution, alumina on a rigid plane, vn = 3.9 m/s\n")
print("Mean over 8 contact phases at dt = Tc/50, and the worst phase at Tc/50 and Tc/400.\n")
print("| e | Hertz mean, Tc/50 | Hertz worst, Tc/50 | Hertz worst, Tc/400 | linear mean, Tc/50 | linear worst, Tc/50 | linear worst, Tc/400 |")
print("|---|---|---|---|---|---|---|")
E, nu, rho, R, v, k = 3.8e11, 0.23, 4000, 0.0025, 3.9, 1e7
m = rho * 4 / 3 * math.pi * R ** 3
es = 1 / ((1 - nu * nu) / E + (1 - nu * nu) / (1000 * E))
tc_h = hertz(m, R, es, v)[2]
tc_l = math.pi * math.sqrt(m / k)
for e in (0.1, 0.3, 0.5, 0.7, 0.9, 0.95):
    cells = []
    for law, tc in (("hertz", tc_h), ("linear", tc_l)):
        for n in (50, 400):
            errs = []
            for i in range(8):
                kw = dict(law=law, r1=R, youngs=E, poisson=nu, density=rho, vn=v, wall_youngs=1000 * E,
                          restitution=e, dt=tc / n, phase=i / 8)
                if law == "linear":
                    kw["stiffness"] = k
                errs.append(impact(**kw)["restitution"] / e - 1)
            if n == 50:
                cells += [f"{sum(errs) / 8:+.2e}", f"{max(errs, key=abs):+.2e}"]
            else:
                cells += [f"{max(errs, key=abs):+.2e}"]
    print(f"| {e} | " + " | ".join(cells) + " |")

print("\n### Test 4: oblique impact, alumina, |v| = 3.9 m/s, mu = 0.092, e = 0.98, Hertz-Mindlin\n")
print("Gross-sliding theory: vt' = vt - mu(1+e)vn, omega' = -(5/2) mu (1+e) vn / R, valid above"
      " tan(theta) = 3.5 mu (1+e) (32.5 deg).\n")
print("| angle (deg) | vt'/vt | sliding vt'/vt | omega' (rad/s) | sliding omega' | contact-patch rebound angle (deg) |")
print("|---|---|---|---|---|---|")
mu, e = 0.092, 0.98
for deg in (5, 10, 15, 20, 25, 30, 35, 40, 50, 60, 70, 80, 85):
    th = math.radians(deg)
    vn, vt = v * math.cos(th), v * math.sin(th)
    out = impact(r1=R, youngs=E, poisson=nu, density=rho, vn=vn, vt=vt, wall_youngs=1000 * E, restitution=e, friction=mu)
    ee = out["restitution"]
    svt = (vt - mu * (1 + ee) * vn) / vt
    sw = -2.5 * mu * (1 + ee) * vn / R
    patch = math.degrees(math.atan((out["rebound_vt"] + R * out["rebound_omega"]) / out["rebound_vn"]))
    print(f"| {deg} | {out['rebound_vt'] / vt:.4f} | {svt:.4f} | {out['rebound_omega']:.1f} | {sw:.1f} | {patch:+.2f} |")
