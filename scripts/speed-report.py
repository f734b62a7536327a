#!/usr/bin/env python3
"""Write docs/speed.md from measurements taken now, on this machine: the criterion benchmarks
(`cargo bench -p tracksim-core --bench runs`), SciPy's LSODA on the same model
(`tests/scipy/lsoda_timing.py`, where SciPy is installed), the whole `tracksim simulate` process
(`scripts/time-process.py`), the real-robot commands (`scripts/bench-logs.py`), and, given the
output of the browser test (`node tests/browser/app.mjs dist`), its timings and the size of the
built wasm. The page is regenerated, never edited: what it says of each figure (the target, the
comparison) lives in ROWS below.

usage: python3 scripts/speed-report.py [--skip-bench] [--browser LOG] [--out docs/speed.md]
  --skip-bench  use the criterion results already under target/criterion
  --browser LOG the browser test's output (its `timing:` lines), with dist/ from the same build
"""
import argparse
import datetime
import glob
import gzip
import json
import os
import platform
import re
import subprocess
import sys

from machine import machine

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# criterion id, what it is, the target or comparison (`{lsoda:T}` is replaced by the ratio to
# LSODA's solve of T seconds measured in the same report)
ROWS = [
    ("right-turn 10 s adaptive",
     "`paper-a-right-turn` 10 s, adaptive (pose error-controlled), end point only", "{lsoda:10}"),
    ("right-turn 100 s adaptive", "`paper-a-right-turn` 100 s, end point only", "{lsoda:100}"),
    ("right-turn 10 s adaptive, samples every 0.01 s",
     "`paper-a-right-turn` 10 s, 1001 samples kept", "target 0.47 ms; {lsoda:10}"),
    ("right-turn 10 s adaptive, samples every 0.01 s streamed",
     "the same, streamed", "{lsoda:10}"),
    ("right-turn 100 s adaptive, samples every 0.01 s",
     "`paper-a-right-turn` 100 s, 10 001 samples kept", "target 1.4 ms; {lsoda:100}"),
    ("right-turn 100 s adaptive, samples every 0.01 s streamed",
     "the same, streamed", "{lsoda:100}"),
    ("right-turn 10 s rk4 dt 1 ms", "`paper-a-right-turn` 10 s, RK4 dt 1 ms (teaching option)", ""),
    ("right-turn 100 s rk4 dt 1 ms", "`paper-a-right-turn` 100 s, RK4 dt 1 ms", ""),
    ("schedule of 1 M rows (1000 s), adaptive",
     "a sprocket schedule of 1 M rows (1000 s, one step per row at least)", "target 2 s"),
    ("paper-b-straight-v1 10 s, two induction motors", "`paper-b-straight-v1` 10 s", ""),
    ("paper-b-single-side-turn-v1 10 s, two induction motors",
     "`paper-b-single-side-turn-v1` 10 s", ""),
    ("paper-b-pivot-turn-v1 10 s, two induction motors", "`paper-b-pivot-turn-v1` 10 s",
     "the app shows paper B's runs within 300 ms"),
    ("fit mu_y, K and the clock offset to a 10 s paper-a-right-turn",
     "3-parameter fit (mu_y, K, clock offset) to a 10 s log", "target 100 ms"),
    ("read a measured log of 1 M rows (t,x,y,psi)",
     "read a measured log of 1 M rows (`t,x,y,psi`, 40 MB)", "target 1 s"),
    ("error figures of a 1 M-row log against a 1001-sample run",
     "error figures (time- and path-aligned) of a 1 M-row log against a 1001-sample run",
     "once per run change; the app sums them across frames, each frame spending a quarter of its interval (4 to 50 ms)"),
    ("right-turn 10 s, contact-patch model, adaptive, samples every 0.01 s",
     "`paper-a-right-turn` 10 s on the contact-patch model, 1001 samples", "target 2 ms"),
    ("steady states of the 135-row MAXXII slip table",
     "steady states of the 135-row MAXXII slip table (contact patch, Newton, warm starts)", ""),
    ("slip fit/fit 6 contact-patch keys to the 135-row MAXXII slip table",
     "slip fit of 6 contact-patch keys to that table", "target 2 s"),
]


def run(argv, **kw):
    return subprocess.run(argv, cwd=ROOT, check=True, capture_output=True, text=True, **kw).stdout


def machine_and_tools():
    """The machine, its system and the Rust compiler."""
    os_name = platform.platform()
    try:
        with open("/etc/os-release") as f:
            os_name = dict(l.strip().split("=", 1) for l in f if "=" in l)["PRETTY_NAME"].strip('"')
    except (OSError, KeyError):
        pass
    rustc = run(["rustc", "--version"]).strip()
    return f"{machine()}, {os_name}, {rustc}"


def criterion_results():
    """Median time in seconds of every benchmark under target/criterion, by its id."""
    out = {}
    for bench in glob.glob(os.path.join(ROOT, "target/criterion/**/new/benchmark.json"),
                           recursive=True):
        with open(bench) as f:
            full_id = json.load(f)["full_id"]
        with open(os.path.join(os.path.dirname(bench), "estimates.json")) as f:
            out[full_id] = json.load(f)["median"]["point_estimate"] * 1e-9
    return out


def seconds(t):
    if t >= 1.0:
        return f"{t:.2f} s"
    if t >= 1e-3:
        return f"{t * 1e3:.3g} ms"
    return f"{t * 1e6:.3g} us"


def lsoda():
    """LSODA's solve time in seconds by T, where SciPy is installed."""
    text = None
    # the interpreter running this script, or the system's (where SciPy usually is)
    for python in [sys.executable, "/usr/bin/python3"]:
        try:
            text = run([python, "tests/scipy/lsoda_timing.py", "10", "100"])
            versions = run([python, "-c", "import sys, numpy, scipy; print(f'Python "
                            "{sys.version.split()[0]}, NumPy {numpy.__version__}, SciPy "
                            "{scipy.__version__}')"]).strip()
            text = f"{python}: {versions}\n{text}"
            break
        except (subprocess.CalledProcessError, OSError):
            continue
    if text is None:
        return {}, []
    found = {}
    for m in re.finditer(r"T = (\d+) s: solve ([\d.]+) ms, solve \+ \d+ rows to CSV ([\d.]+) ms",
                         text):
        found[m.group(1)] = float(m.group(2)) * 1e-3
        found[m.group(1) + " written"] = float(m.group(3)) * 1e-3
    return found, text.strip().splitlines()


def comparison(text, t, lsoda_s):
    def ratio(m):
        ref = lsoda_s.get(m.group(1))
        return f"LSODA {seconds(ref)}: {ref / t:.0f}x" if ref else "LSODA not measured"
    return re.sub(r"\{lsoda:(\d+)\}", ratio, text)


def browser(path):
    """The browser test's timing lines and the built wasm's size."""
    lines = []
    with open(path) as f:
        for line in f:
            if line.startswith("timing:"):
                lines.append(line[len("timing:"):].strip())
    wasm = sorted(glob.glob(os.path.join(ROOT, "dist/*.wasm")))
    size = None
    if wasm:
        with open(wasm[0], "rb") as f:
            raw = f.read()
        size = (len(raw), len(gzip.compress(raw, 9)))
    return lines, size


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--skip-bench", action="store_true")
    ap.add_argument("--browser")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs/speed.md"))
    a = ap.parse_args()
    if not a.skip_bench:
        print("criterion benchmarks (several minutes)...", file=sys.stderr)
        run(["cargo", "bench", "--locked", "-p", "tracksim-core", "--bench", "runs", "--",
             "--noplot"])
    results = criterion_results()
    print("LSODA...", file=sys.stderr)
    lsoda_s, lsoda_lines = lsoda()
    run(["cargo", "build", "--locked", "--release", "-p", "tracksim-cli"])
    binary = "target/release/tracksim"  # relative: the scripts run in the repository
    print("whole process...", file=sys.stderr)
    process = run([sys.executable, "scripts/time-process.py", "--runs", "40", "--t-end", "100",
                   "--t-end", "1000", binary]).strip().splitlines()
    print("real-robot commands...", file=sys.stderr)
    logs = run([sys.executable, "scripts/bench-logs.py", "--runs", "3", binary]).strip()

    out = ["# Speed", "",
           f"Written by `scripts/speed-report.py` on {datetime.date.today().isoformat()}, on "
           f"{machine_and_tools()}. Compare figures within one machine and one stretch only (a shared "
           "VM's speed drifts by up to 1.5x); regenerate the page rather than edit it.", "",
           "## The core (criterion, release with LTO, median)", "",
           "| run | time | target or comparison |", "|---|---|---|"]
    for key, what, note in ROWS:
        t = results.get(key)
        if t is None:
            out.append(f"| {what} | not measured | |")
        else:
            out.append(f"| {what} | {seconds(t)} | {comparison(note, t, lsoda_s)} |")
    out += ["", "LSODA is SciPy's LSODA on the same model (`tests/scipy/lsoda_timing.py`, the "
            "interpreter's start not counted):", ""]
    out += [f"    {l}" for l in lsoda_lines] or ["    (SciPy is not installed here)"]
    out += ["", "## The whole process", "",
            "`tracksim simulate --preset paper-a-right-turn --t-end T --out-dt 0.01 --out FILE` "
            "as a user waits for it, a new file each run (`scripts/time-process.py`; the spawn's "
            "own cost is `/bin/true`'s). The targets: 10x LSODA's solve and write at T = 100 s, "
            "and memory that stays flat for any T (the rows are written while the run goes, by "
            "a writer thread on the other core).", ""]
    out += [f"    {l}" for l in process]
    median = re.search(r"T = 100 s, .*?median ([\d.]+) ms", "\n".join(process))
    written = lsoda_s.get("100 written")
    if median and written:
        t = float(median.group(1)) * 1e-3
        out += ["", f"At T = 100 s the median process takes {seconds(t)} against LSODA's "
                f"{seconds(written)} to solve and write the same rows: {written / t:.1f}x "
                "(target 10x)."]
    out += ["", "## Real robots", "",
            "The Warthog's 178 training windows (`scripts/bench-logs.py`; targets: `compare` 1 "
            "s, `fit` 10 s):", "", logs]
    out += ["", "## In the browser", ""]
    if a.browser:
        lines, size = browser(a.browser)
        out.append("Headless Chromium with SwiftShader WebGL2, the browser test "
                   "(`node tests/browser/app.mjs dist`) of the same build:")
        out.append("")
        out += [f"- {l}" for l in lines]
        if size:
            out += ["", f"The release wasm: {size[0]:,} bytes, {size[1]:,} gzipped (target "
                    "2.5 MiB gzipped; `scripts/check.sh` fails above 3 MiB)."]
    else:
        out.append("Not measured in this report (pass `--browser LOG` with the browser test's "
                   "output).")
    with open(a.out, "w") as f:
        f.write("\n".join(out) + "\n")
    print(f"wrote {a.out}", file=sys.stderr)


if __name__ == "__main__":
    main()
