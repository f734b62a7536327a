#!/usr/bin/env python3
"""Time the whole `tracksim simulate` process, as a user waits for it:
`tracksim simulate --preset paper-a-right-turn --t-end T --out-dt 0.01 --out FILE` (README,
Speed). Each run writes a new file (over an existing one the filesystem frees the old blocks on
the rename, which is not the tool's time), is timed from the spawn to the exit, and the file is
removed afterwards. Several binaries are alternated run by run, so a slow stretch of a shared
machine hits them alike; `/bin/true` is timed the same way for the spawn's own cost.

usage: scripts/time-process.py [--runs N] [--t-end T ...] BINARY [BINARY ...]
   e.g. scripts/time-process.py --t-end 100 --t-end 1000 target/release/tracksim
"""
import argparse
import os
import statistics
import tempfile
import time


def spawn(argv):
    """Wall time of one process from spawn to exit, in ms, and its exit status."""
    t0 = time.perf_counter()
    pid = os.posix_spawn(argv[0], argv, os.environ)
    _, status, _ = os.wait4(pid, 0)
    return (time.perf_counter() - t0) * 1e3, status


def resident_mb(argv):
    """The largest resident memory of a process, in MB, by GNU time (`/usr/bin/time -f %M`), or
    None without it. (The rusage that Python's wait4 returns starts from the parent's own size.)"""
    if not os.path.exists("/usr/bin/time"):
        return None
    with tempfile.NamedTemporaryFile("r") as out:
        pid = os.posix_spawn("/usr/bin/time", ["/usr/bin/time", "-o", out.name, "-f", "%M",
                                                *argv], os.environ)
        os.wait4(pid, 0)
        return int(out.read().split()[-1]) / 1024


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=40)
    ap.add_argument("--t-end", type=float, action="append")
    ap.add_argument("binaries", nargs="+")
    a = ap.parse_args()
    ends = a.t_end or [100.0, 1000.0]
    true = [spawn(["/bin/true"])[0] for _ in range(a.runs)]
    print(f"/bin/true: fastest {min(true):.2f} ms, median {statistics.median(true):.2f} ms")
    with tempfile.TemporaryDirectory() as d:
        for t_end in ends:
            runs = a.runs if t_end <= 100 else max(5, a.runs // 4)
            times = {b: [] for b in a.binaries}
            for i in range(runs):
                for k, b in enumerate(a.binaries):
                    out = os.path.join(d, f"run{i}-{k}.csv")
                    ms, status = spawn([os.path.abspath(b), "simulate", "--preset",
                                        "paper-a-right-turn", "--t-end", f"{t_end:g}",
                                        "--out-dt", "0.01", "--out", out])
                    if status != 0:
                        raise SystemExit(f"{b} failed (status {status})")
                    times[b].append(ms)
                    os.unlink(out)
            for b, v in times.items():
                out = os.path.join(d, "memory.csv")
                mb = resident_mb([os.path.abspath(b), "simulate", "--preset", "paper-a-right-turn",
                                  "--t-end", f"{t_end:g}", "--out-dt", "0.01", "--out", out])
                os.unlink(out)
                memory = f", {mb:.1f} MB resident at most" if mb is not None else ""
                print(f"T = {t_end:g} s, {b}: fastest {min(v):.2f} ms, median "
                      f"{statistics.median(v):.2f} ms ({runs} runs){memory}")


if __name__ == "__main__":
    main()
