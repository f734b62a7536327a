#!/usr/bin/env python3
"""Independent re-implementation of tracksim's vehicle model (shared/model.md section 2) in
NumPy/SciPy, checked against the `tracksim` binary on seeded random vehicles and manoeuvres.

Nothing here is shared with the Rust code: the lateral friction integrals are done by
Gauss-Legendre quadrature between the kinks of the regularised sign (the Rust core uses closed
forms), the thrust bracket by its own series/exp, and the ODE by SciPy's Radau at tight
tolerances. The contract checked is the project's numerics contract: the default tracksim run lies
within max(0.1 % of the path's extent, 1 mm) of the converged solution at every output time.

usage: crosscheck.py TRACKSIM_BINARY [N_CASES] [SEED]
"""
import json
import math
import subprocess
import sys

import numpy as np
from scipy.integrate import solve_ivp

G = 9.81
EPS = 0.01  # the default stick-band speed v_eps, m/s
GL_X, GL_W = np.polynomial.legendre.leggauss(8)


def reg_sign(x):
    return np.clip(x / EPS, -1.0, 1.0)


def lateral(v, w, l):
    """(I0, I1) = integrals over s in [-l, l] of sign_eps(v + w s) and s sign_eps(v + w s)."""
    cuts = [-l, l]
    if w != 0.0:
        for z in (-EPS, EPS):
            s = (z - v) / w
            if -l < s < l:
                cuts.append(s)
    cuts.sort()
    i0 = i1 = 0.0
    for a, b in zip(cuts[:-1], cuts[1:]):
        s = 0.5 * (a + b) + 0.5 * (b - a) * GL_X
        f = reg_sign(v + w * s)
        i0 += 0.5 * (b - a) * np.dot(GL_W, f)
        i1 += 0.5 * (b - a) * np.dot(GL_W, s * f)
    return i0, i1


def thrust(fmax, sprocket, ground, L, K):
    den = max(abs(sprocket), abs(ground), EPS)
    i = min(max((sprocket - ground) / den, -1.0), 1.0)
    x = abs(i) * L / K
    if x < 1e-4:
        br = x / 2 - x * x / 6 + x ** 3 / 24
    else:
        br = 1.0 - (1.0 - math.exp(-x)) / x
    return math.copysign(fmax * br, i) if i != 0 else 0.0


def rhs(p, wl, wr):
    m, I, b, l, r, A = p["m"], p["I"], p["b"], p["l"], p["r"], p["A"]
    wt = 0.5 * m * G
    fmax = A * p["c"] + wt * math.tan(p["phi"])
    fy = p["mu_y"] * wt / (2 * l)
    res = p["mu_x"] * wt
    L, K = 2 * l, p["K"]

    def f(_t, y):
        _, _, psi, u, v, w = y
        vl, vr = u - b * w, u + b * w
        fl = thrust(fmax, r * wl, vl, L, K)
        fr = thrust(fmax, r * wr, vr, L, K)
        rl = res * reg_sign(vl)
        rr = res * reg_sign(vr)
        i0, i1 = lateral(v, w, l)
        flat, mlat = -2 * fy * i0, -2 * fy * i1
        du = (fl + fr - rl - rr) / m + v * w
        dv = flat / m - u * w
        dw = (b * (fr - rr) - b * (fl - rl) + mlat) / I
        return [u * math.cos(psi) - v * math.sin(psi), u * math.sin(psi) + v * math.cos(psi), w, du, dv, dw]

    return f


def random_case(rng, kind):
    m = math.exp(rng.uniform(math.log(20.0), math.log(2.0e5)))
    size = (m / 150.0) ** (1 / 3)
    b = 0.369 * size * rng.uniform(0.7, 1.3)
    l = 0.58 * size * rng.uniform(0.7, 1.3)
    r = 0.15 * size * rng.uniform(0.6, 1.4)
    p = {
        "m": m, "b": b, "l": l, "r": r,
        "A": 2 * l * 0.111 * size * rng.uniform(0.6, 1.6),
        "I": m * ((2 * l) ** 2 + (2 * b) ** 2) / 12 * rng.uniform(0.7, 1.3),
        "c": 0.0 if rng.uniform() < 0.2 else math.exp(rng.uniform(0.0, math.log(7e4))),
        "phi": rng.uniform(0.2, 0.7),
        "K": math.exp(rng.uniform(math.log(2e-3), math.log(0.05))),
        "mu_x": rng.uniform(0.03, 0.3),
        "mu_y": rng.uniform(0.3, 0.9),
    }
    speed = rng.uniform(0.1, 2.0) * math.sqrt(size)
    p["V0"] = 0.0 if rng.uniform() < 0.5 else speed * rng.uniform()
    t_end = round(rng.uniform(3.0, 12.0), 2)
    w = speed / r
    wl, wr = {
        "straight": (w, w),
        "gentle": (w, w * rng.uniform(0.8, 0.95)),
        "tight": (w * rng.uniform(0.1, 0.5), w),
        "pivot": (0.5 * w, -0.5 * w),
        "reversing": (-w, -w * rng.uniform(0.6, 1.0)),
        "creeping": (0.01 / r, 0.006 / r),
        "stopped": (0.0, 0.0),
        "one-stopped": (w, 0.0),
    }[kind]
    return p, wl, wr, t_end


def main():
    exe = sys.argv[1]
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 24
    seed = int(sys.argv[3]) if len(sys.argv) > 3 else 20261214
    rng = np.random.default_rng(seed)
    kinds = ["straight", "gentle", "tight", "pivot", "reversing", "creeping", "stopped", "one-stopped"]
    failed, worst = 0, 0.0
    for k in range(n):
        kind = kinds[k % len(kinds)]
        p, wl, wr, t_end = random_case(rng, kind)
        args = [exe, "simulate", "--preset", "paper-a-straight", "--omega", f"{wl!r},{wr!r}",
                "--t-end", repr(t_end), "--out-dt", "0.1", "--format", "json"]
        for key, val in p.items():
            args += ["--set", f"{key}={val!r}"]
        out = subprocess.run(args, capture_output=True, text=True, timeout=120)
        if out.returncode != 0:
            print(f"case {k} ({kind}): tracksim failed: {out.stderr.strip()}")
            failed += 1
            continue
        doc = json.loads(out.stdout)
        rows = np.array(doc["rows"])
        t = rows[:, 0]
        sol = solve_ivp(rhs(p, wl, wr), (0.0, t_end), [0, 0, 0, p["V0"], 0, 0], method="Radau",
                        t_eval=t, rtol=1e-10, atol=1e-12, max_step=0.05)
        if not sol.success:
            print(f"case {k} ({kind}): SciPy failed: {sol.message}")
            failed += 1
            continue
        x, y = sol.y[0], sol.y[1]
        extent = math.hypot(x.max() - x.min(), y.max() - y.min())
        gap = float(np.max(np.hypot(rows[:, 1] - x, rows[:, 2] - y)))
        allowed = max(1e-3 * extent, 1e-3)
        worst = max(worst, gap / allowed)
        status = "ok" if gap <= allowed else "FAILED"
        if gap > allowed:
            failed += 1
        print(f"case {k:2} {kind:<11} m = {p['m']:10.1f} kg: gap {gap:.2e} m of extent {extent:8.3f} m "
              f"(allowed {allowed:.2e}) {status}")
    print(f"scipy cross-check: {n - failed} passed, {failed} failed; worst case used "
          f"{100 * worst:.1f} % of the allowed error")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
