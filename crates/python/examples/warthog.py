"""The Warthog's training windows in pandas: fit the ground over half the constant-command steps,
predict the other half's windows from their own first samples and wheel speeds, and plot one
window measured against predicted (matplotlib, where installed).

    pip install ./crates/python pandas matplotlib
    python3 crates/python/examples/warthog.py data/warthog-drive/windows-train.csv
"""
import sys

import numpy as np
import pandas as pd

import tracksim

path = sys.argv[1] if len(sys.argv) > 1 else "data/warthog-drive/windows-train.csv"
windows = pd.read_csv(path)

# whole steps on either side: no window of one step both fitted and scored
steps = np.sort(windows["calib_step"].unique())
train = windows[windows["calib_step"].isin(steps[::2])]
test = windows[~windows["calib_step"].isin(steps[::2])]

log = dict(segment_by="window", align="run-from-log", drive_from_log="measured")
fit = tracksim.fit("warthog", train, **log)  # the preset names the keys to calibrate
fitted = {p["key"]: p["value"] for p in fit["params"]}
for p in fit["params"]:
    print(f"{p['key']:>6} = {p['value']:.4f} +- {p['std_error']:.4f}")

scores = tracksim.compare("warthog", test, set=fitted, **log)
s = scores["summary"]
print(f"{s['segments']} windows kept apart: median end error {s['end_error_m']['median']:.3f} m, "
      f"{s['end_yaw_error_rad']['median']:.3f} rad")
per_window = pd.DataFrame(scores["segments"])
print(per_window.describe())

segments = tracksim.predict("warthog", test, set=fitted, **log)
seg, run, measured = segments[0]
try:
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no plot")
else:
    plt.plot(measured["x"], measured["y"], "o-", label=f"window {seg}, measured")
    plt.plot(run["x"], run["y"], label="predicted from its first samples")
    plt.axis("equal")
    plt.xlabel("x (m)")
    plt.ylabel("y (m)")
    plt.legend()
    plt.savefig("warthog-window.png", dpi=120)
    print("wrote warthog-window.png")
