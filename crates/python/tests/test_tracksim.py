"""The Python package against the command-line tool and the core's own rules."""

import csv
import io
import json
import os
import shutil
import subprocess

import numpy as np
import pytest

import tracksim

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))


def cli():
    """The command-line tool built by the workspace (`TRACKSIM_CLI` names another)."""
    for p in [os.environ.get("TRACKSIM_CLI"),
              os.path.join(ROOT, "target", "debug", "tracksim"),
              os.path.join(ROOT, "target", "release", "tracksim"),
              shutil.which("tracksim")]:
        if p and os.path.exists(p):
            return p
    pytest.skip("the tracksim binary is not built")


def run_cli(*args):
    return subprocess.run([cli(), *args], capture_output=True, text=True)


def test_a_run_equals_the_tools_output_to_the_bit():
    for args, kw in [
        (["--preset", "paper-a-right-turn"], {}),
        (["--preset", "paper-b-pivot-turn-v1", "--t-end", "3"], {"t_end": 3}),
        (["--preset", "warthog", "--omega", "9,4", "--set", "V0=1.5"],
         {"omega": (9, 4), "set": {"V0": 1.5}}),
        (["--preset", "paper-a-straight", "--ch2", "220", "--ch4", "150", "--t-end", "4"],
         {"bytes": (220, 150), "t_end": 4}),
    ]:
        o = run_cli("simulate", *args)
        assert o.returncode == 0, o.stderr
        rows = list(csv.reader(io.StringIO(o.stdout)))
        header, data = rows[0], np.array(rows[1:], dtype=float)
        run = tracksim.simulate(args[1], **kw)
        assert run.columns == header
        # the units the tool's JSON names, one a column
        doc = json.loads(run_cli("simulate", *args, "--format", "json", "--out-dt", "1").stdout)
        assert run.units == dict(zip(doc["columns"], doc["units"])) and all(run.units.values())
        for k, c in enumerate(header):
            # the tool prints the shortest text that reads back as the same double
            assert np.array_equal(run[c], data[:, k]), (args, c)


def test_a_fit_recovers_known_parameters():
    truth = tracksim.simulate("paper-a-right-turn", set={"mu_y": 0.45}, out_dt=0.1)
    log = {"t": truth["t"], "x": truth["x"], "y": truth["y"]}
    r = tracksim.fit("paper-a-right-turn", log, free=["mu_y"], out_dt=0.1)
    array = np.column_stack([truth["t"], truth["x"], truth["y"]])
    assert tracksim.fit("paper-a-right-turn", array, free=["mu_y"], out_dt=0.1) == r
    (p,) = r["params"]
    assert p["key"] == "mu_y" and p["identifiable"]
    assert abs(p["value"] - 0.45) < 1e-3, r
    assert r["rms_after_m"] < 1e-3 < r["rms_before_m"]


def test_bad_input_raises_the_tools_message():
    for args, kw in [
        (["--preset", "nope"], {"preset": "nope"}),
        (["--preset", "paper-a-right-turn", "--set", "mu_y=5"],
         {"preset": "paper-a-right-turn", "set": {"mu_y": 5}}),
        (["--preset", "paper-a-right-turn", "--set", "bogus=1"],
         {"preset": "paper-a-right-turn", "set": {"bogus": 1}}),
    ]:
        o = run_cli("simulate", *args)
        assert o.returncode == 2
        message = o.stderr.strip().removeprefix("tracksim: ").split(" (`tracksim params`")[0]
        with pytest.raises(ValueError) as e:
            tracksim.simulate(**kw)
        assert str(e.value).startswith(message), (str(e.value), message)


def test_segments_compare_and_fit_name_the_figures_as_the_tool_does():
    rows = []
    for k, (wl, wr, v0) in enumerate([(6, 6, 1.8), (9, 3, 1.0), (-4, 4, 0.0)]):
        r = tracksim.simulate("warthog", omega=(wl, wr), set={"V0": v0}, t_end=1.95, out_dt=0.05)
        for i in range(len(r)):
            rows.append((f"r{k}", r["t"][i] + 100 * k, r["x"][i], r["y"][i], r["psi"][i],
                         r["omega_l"][i], r["omega_r"][i]))
    log = {name: np.array([row[j] for row in rows]) if j else [row[0] for row in rows]
           for j, name in enumerate(["run", "t", "x", "y", "yaw", "w_l", "w_r"])}
    text = "run,t,x,y,yaw,w_l,w_r\n" + "".join(",".join(map(str, r)) + "\n" for r in rows)
    c = tracksim.compare("warthog", text, segment_by="run", align="run-from-log",
                         drive_from_log="measured")
    assert [s["id"] for s in c["segments"]] == ["r0", "r1", "r2"]
    for k in ["end_error_m", "end_yaw_error_rad", "rms_m"]:
        assert set(c["summary"][k]) == {"median", "mean"}
    assert c["summary"]["end_error_m"]["median"] < 0.1
    f = tracksim.fit("warthog", text, segment_by="run", align="run-from-log",
                     drive_from_log="measured", free=["phi"])
    assert [p["key"] for p in f["params"]] == ["phi"]
    assert f["summary"]["end_error_m"]["median"] < 0.1
    with pytest.raises(ValueError, match="segment column `lap` is not in the header"):
        tracksim.compare("warthog", text, segment_by="lap")
    # left unsaid, a log of many runs is started and driven from itself, as the tool does it
    plain = tracksim.compare("warthog", text, segment_by="run")
    assert plain["segments"] == c["segments"]
    assert "align run-from-log" in plain["notes"][0]
    # an input given asks for the scenario's input instead of the log's speeds
    own = tracksim.compare("warthog", text, segment_by="run", omega=(5, 5))
    assert own["segments"] != c["segments"]
    assert log["run"][0] == "r0"


def test_simulate_many_runs_each_config_as_simulate_does():
    configs = [{"preset": "paper-a-right-turn", "set": {"mu_y": m}} for m in (0.3, 0.45, 0.6)]
    many = tracksim.simulate_many(configs, threads=2)
    for c, r in zip(configs, many):
        one = tracksim.simulate(**c)
        assert np.array_equal(one["x"], r["x"]) and np.array_equal(one["y"], r["y"])
    with pytest.raises(ValueError, match="run 1: "):
        tracksim.simulate_many([configs[0], {"preset": "nope"}])


def test_registry_presets_steady_and_slip():
    keys = {p["key"]: p for p in tracksim.params()}
    assert keys["mu_y"]["min"] == 0 and keys["mu_y"]["max"] == 2 and keys["Vy0"]["unit"] == "m/s"
    names = [p["name"] for p in tracksim.presets()]
    assert "warthog" in names and "maxxii-indoor-turn" in names
    s = tracksim.steady("paper-a-straight", omega=(5, 5))
    assert abs(s["steady_state"]["omega_rad_s"][0] - 5) < 1e-12
    table = os.path.join(ROOT, "data", "maxxii-indoor", "slip-train.csv")
    r = tracksim.fit_slip("maxxii-indoor-turn", table, free=["phi"])
    assert r["score_after"]["beta_l_m_s"] <= r["score_before"]["beta_l_m_s"] + 1e-12
    # the preset predicts the table as `tracksim steady --slip` does, from either speed layout
    p = tracksim.steady_slip("maxxii-indoor-turn", table)
    assert len(p["steady_states"]) == p["score"]["rows"] == 135 and p["notes"] == []
    assert p["score"]["beta_l_m_s"] == pytest.approx(r["score_before"]["beta_l_m_s"], abs=1e-12)
    pd = pytest.importorskip("pandas")
    frame = pd.read_csv(table)[["wheel_l", "wheel_r", "beta_l", "beta_r", "alpha"]]
    m = tracksim.steady_slip("maxxii-indoor-turn", frame)
    assert "N = 34.45" in m["notes"][0]
    assert m["score"]["beta_r_m_s"] == pytest.approx(p["score"]["beta_r_m_s"], abs=1e-5)
    with pytest.raises(ValueError, match="wheel_l"):
        tracksim.steady_slip("maxxii-indoor-turn", frame[["beta_l", "beta_r", "alpha"]])


def test_pandas_frames_in_and_out():
    pd = pytest.importorskip("pandas")
    run = tracksim.simulate("paper-a-right-turn", out_dt=0.5)
    df = run.to_pandas()
    assert list(df.columns) == run.columns and len(df) == len(run)
    c = tracksim.compare("paper-a-right-turn", df[["t", "x", "y"]])
    assert c["trajectory"]["rms_m"] < 1e-9
    assert isinstance(pd.DataFrame, type)


def test_predict_gives_each_segments_run_and_its_log():
    path = os.path.join(ROOT, "data", "warthog-drive", "windows-train.csv")
    with open(path) as f:
        text = "".join(f.readline() for _ in range(1 + 40 * 3))
    segs = tracksim.predict("warthog", text, segment_by="window", align="run-from-log",
                            drive_from_log="measured")
    assert [s[0] for s in segs] == ["6", "7", "8"]
    for seg, run, log in segs:
        assert set(log) == {"t", "x", "y", "psi"} and len(log["t"]) >= 3
        # the run lasts to the last row; a held last pose is compared where it appeared
        assert abs(run["t"][-1] - 1.95) < 1e-9 and log["t"][-1] <= run["t"][-1]


def test_a_log_file_in_any_encoding_reads_as_the_tool_reads_it(tmp_path):
    text = "time [s];x [m];y [m];T (°C)\n0;0;0;20\n1;0,5;0;20\n2;1;0,1;21\n"
    utf8 = tmp_path / "log-utf8.csv"
    utf8.write_text(text, encoding="utf-8")
    want = tracksim.compare("paper-a-right-turn", str(utf8))
    # Excel's "Unicode Text" (UTF-16 with its mark) and an older spreadsheet's Windows-1252
    for name, data in [("log-utf16.csv", text.encode("utf-16")),
                       ("log-1252.csv", text.encode("cp1252"))]:
        p = tmp_path / name
        p.write_bytes(data)
        with pytest.warns(UserWarning, match="read as"):
            got = tracksim.compare("paper-a-right-turn", str(p))
        assert got == want
        o = run_cli("compare", "--preset", "paper-a-right-turn", "--measured", str(p))
        assert o.returncode == 0 and "note:" in o.stderr and "read as" in o.stderr, o.stderr
    # a workbook is refused in one line naming the file, as the tool refuses it
    book = tmp_path / "log.xlsx"
    book.write_bytes(b"PK\x03\x04\x14\x00\x06\x00")
    with pytest.raises(ValueError, match=r"log\.xlsx: a zip archive"):
        tracksim.compare("paper-a-right-turn", str(book))
    o = run_cli("compare", "--preset", "paper-a-right-turn", "--measured", str(book))
    assert o.returncode == 2 and "a zip archive" in o.stderr and "\n" not in o.stderr.strip()
    # a file over the size a reader takes (sparse: no disk used) is refused before it is read,
    # in the tool's words
    huge = tmp_path / "huge.csv"
    with open(huge, "wb") as f:
        f.truncate((1 << 30) + 1)
    with pytest.raises(ValueError, match=r"huge\.csv: 1073741825 bytes \(1\.0 GiB\), more than the 1 GiB"):
        tracksim.compare("paper-a-right-turn", str(huge))
    o = run_cli("compare", "--preset", "paper-a-right-turn", "--measured", str(huge))
    assert o.returncode == 2 and "more than the 1 GiB" in o.stderr, o.stderr
