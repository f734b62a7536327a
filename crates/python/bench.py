"""Benchmarks of the Python package (docs/python.md, Speed), printed with the machine they ran on:

- the call overhead of ``simulate`` for paper A's 10 s run: the fastest of many calls from
  Python (request, run, NumPy arrays) against the fastest of as many runs timed inside the
  native code;
- a sweep on 1 and on 2 threads: ``simulate_many`` and a ``ThreadPoolExecutor`` of ``simulate``.

usage: python3 crates/python/bench.py [--runs N]
"""
import argparse
import json
import os
import platform
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import tracksim
from tracksim import _tracksim


sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../scripts"))
from machine import machine as cpu  # noqa: E402


def machine():
    return f"{cpu()}, Python {platform.python_version()}"


def best(f, n):
    t = float("inf")
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        t = min(t, time.perf_counter() - t0)
    return t


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=300)
    a = ap.parse_args()
    print(f"machine: {machine()}")
    req = json.dumps({"preset": "paper-a-right-turn", "t_end": 10})
    native = _tracksim.bench_native(req, a.runs)
    call = best(lambda: tracksim.simulate("paper-a-right-turn", t_end=10), a.runs)
    print(f"paper-a-right-turn, 10 s: native run {native * 1e6:.0f} us, simulate() {call * 1e6:.0f} us, "
          f"overhead {(call - native) * 1e6:.0f} us (fastest of {a.runs})")
    configs = [{"preset": "paper-a-right-turn", "t_end": 10, "set": {"mu_y": 0.2 + 0.01 * k}}
               for k in range(64)]
    for name, run in [
        ("simulate_many", lambda th: tracksim.simulate_many(configs, threads=th)),
        ("ThreadPoolExecutor(simulate)",
         lambda th: list(ThreadPoolExecutor(th).map(lambda c: tracksim.simulate(**c), configs))),
    ]:
        one = best(lambda: run(1), 5)
        two = best(lambda: run(2), 5)
        print(f"{name}, 64 runs: 1 thread {one * 1e3:.1f} ms, 2 threads {two * 1e3:.1f} ms, "
              f"speed-up {one / two:.2f}x")


if __name__ == "__main__":
    main()
