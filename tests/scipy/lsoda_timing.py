#!/usr/bin/env python3
"""Time SciPy's LSODA on paper-a-right-turn (the model of crosscheck.py), the baseline of the
README's speed targets (LSODA against tracksim), on this machine and at this moment: the solve alone, and the
solve plus writing the samples every 0.01 s as CSV (the states, with `repr` round-trip text).
The interpreter's start and the imports are not counted (in LSODA's favour). Not run by CI.

usage: lsoda_timing.py [T_END...]   (default 10 100 1000)
"""
import os
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from crosscheck import rhs  # noqa: E402

PARAMS = {"m": 150.0, "I": 54.55, "b": 0.369, "l": 0.58, "r": 0.15, "A": 0.129, "c": 0.6895,
          "phi": 0.5934, "K": 0.006, "mu_x": 0.2, "mu_y": 0.55, "V0": 0.79}


def best_of(n, f):
    ts = []
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return min(ts)


def main():
    ends = [float(a) for a in sys.argv[1:]] or [10.0, 100.0, 1000.0]
    f = rhs(PARAMS, 7.65, 2.83)
    y0 = [0, 0, 0, PARAMS["V0"], 0, 0]
    for t_end in ends:
        grid = np.arange(0.0, t_end + 1e-9, 0.01)
        solve = lambda: solve_ivp(f, (0.0, t_end), y0, method="LSODA")  # noqa: E731

        def solve_and_write():
            sol = solve_ivp(f, (0.0, t_end), y0, method="LSODA", t_eval=grid)
            with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=True) as out:
                out.write("t,x,y,psi,u,v,w\n")
                for row in np.column_stack([sol.t, sol.y.T]):
                    out.write(",".join(repr(float(v)) for v in row) + "\n")

        n = 5 if t_end <= 100 else 2
        print(f"LSODA paper-a-right-turn T = {t_end:g} s: solve {1e3 * best_of(n, solve):.1f} ms, "
              f"solve + {len(grid)} rows to CSV {1e3 * best_of(n, solve_and_write):.1f} ms (fastest of {n})")


if __name__ == "__main__":
    main()
