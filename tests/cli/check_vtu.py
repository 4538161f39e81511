#!/usr/bin/env python3
"""Reads the drum demo's VTU output back with meshio (an independent reader) and checks it
against values known from the set-up: radius, mass = rho 4/3 pi r^3, inside the drum, ids."""
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

try:
    import meshio
    import numpy as np
except ImportError as e:
    sys.exit(f"needs python3-meshio and python3-numpy (Debian packages for /usr/bin/python3): {e}")

exe, out = sys.argv[1], sys.argv[2]
r, rho, R = 0.002, 2500.0, 0.04
subprocess.run([exe, "--out", out, "--time", "0.02", "--settle", "0.005", "--frames", "2",
                "--particle-radius", str(r)], check=True, capture_output=True)
pvd = ET.parse(os.path.join(out, "drum.pvd")).getroot()
files = [d.get("file") for d in pvd.iter("DataSet")]
times = [float(d.get("timestep")) for d in pvd.iter("DataSet")]
assert len(files) >= 2, files
assert all(b > a for a, b in zip(times, times[1:])), times

failures = []
for f in files:
    mesh = meshio.read(os.path.join(out, f))
    pts = mesh.points
    n = len(pts)
    # meshio returns one-component arrays as (n, 1)
    pd = {k: (np.asarray(v).ravel() if np.asarray(v).size == n else np.asarray(v)) for k, v in mesh.point_data.items()}
    for key in ("radius", "velocity", "angular_velocity", "mass", "inv_mass", "id", "material", "force", "torque"):
        if key not in pd:
            failures.append(f"{f}: no point data '{key}'")
    if failures:
        break
    if not np.allclose(pd["radius"], r, rtol=1e-12):
        failures.append(f"{f}: radius")
    if not np.allclose(pd["mass"], rho * 4 / 3 * math.pi * r ** 3, rtol=1e-12):
        failures.append(f"{f}: mass")
    if not np.allclose(pd["inv_mass"] * pd["mass"], 1.0, rtol=1e-12):
        failures.append(f"{f}: inv_mass")
    if sorted(pd["id"].astype(int).tolist()) != list(range(n)):
        failures.append(f"{f}: ids are not 0..n-1")
    rho_xz = np.hypot(pts[:, 0], pts[:, 2])
    if rho_xz.max() > R - r + 0.1 * r:
        failures.append(f"{f}: a particle outside the drum ({rho_xz.max()})")
    if pd["velocity"].shape != (n, 3) or not np.isfinite(pd["velocity"]).all():
        failures.append(f"{f}: velocity")
    print(f"{f}: {n} particles, |v|max {np.abs(pd['velocity']).max():.3g} m/s")
if failures:
    sys.exit("FAILED: " + "; ".join(failures))
print("VTU read back: all checks passed")
