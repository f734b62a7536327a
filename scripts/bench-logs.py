#!/usr/bin/env python3
"""Time the real-robot studies as a user waits for them (docs/validation-real.md, Speed): over
the Warthog's 178 training windows, `tracksim compare` and `tracksim fit` with `--segment-by
window --align run-from-log --drive-from-log measured|commanded`, the fit from the preset's
calibrated values and from generic starting values (phi 0.675, K 0.02, mu_x 0.05, k_v 0, as an
uncalibrated robot would start). Each command runs `--runs` times; the fastest and the median
wall time of the whole process are printed with the machine they ran on.

usage: scripts/bench-logs.py [--runs N] [BINARY]   (default target/release/tracksim)
"""
import argparse
import os
import platform
import statistics
import subprocess
import time

from machine import machine

DATA = "data/warthog-drive/windows-train.csv"
GENERIC = ["--set", "phi=0.6747", "--set", "K=0.02", "--set", "mu_x=0.05", "--set", "k_v=0"]


def timed(argv):
    t0 = time.perf_counter()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("binary", nargs="?", default="target/release/tracksim")
    a = ap.parse_args()
    common = ["--preset", "warthog", "--measured", DATA, "--segment-by", "window",
              "--align", "run-from-log"]
    cases = [
        ("compare, measured speeds", ["compare", *common, "--drive-from-log", "measured"]),
        ("compare, commanded speeds", ["compare", *common, "--drive-from-log", "commanded"]),
        ("fit, measured speeds, from the preset", ["fit", *common, "--drive-from-log", "measured"]),
        ("fit, commanded speeds, from the preset", ["fit", *common, "--drive-from-log", "commanded"]),
        ("fit, measured speeds, from generic values",
         ["fit", *common, "--drive-from-log", "measured", *GENERIC]),
    ]
    print(f"machine: {machine()}; {a.runs} runs each; whole process, wall time")
    print("| command (178 windows) | fastest s | median s |")
    print("|---|---|---|")
    for name, args in cases:
        t = [timed([a.binary, *args]) for _ in range(a.runs)]
        print(f"| {name} | {min(t):.2f} | {statistics.median(t):.2f} |")


if __name__ == "__main__":
    main()
