"""tracksim: a tracked (and skid-steer) vehicle model with soil, fitted to logs.

The same Rust core as the `tracksim` command-line tool and the web app: runs come back as NumPy
arrays, fits and comparisons as dicts, bad input as ``ValueError`` with the tool's one-line
message. Names follow the command-line tool (``--drive-from-log`` is ``drive_from_log=``).

    >>> import tracksim
    >>> run = tracksim.simulate("paper-a-right-turn", set={"mu_y": 0.5}, t_end=10)
    >>> run["y"][-1] < 0          # it turns right
    True

Runs release the interpreter while they compute, so a ``ThreadPoolExecutor`` (or
``simulate_many``) keeps every core busy.
"""

import json
import os
import warnings

import numpy as np

from . import _tracksim as _native

__all__ = [
    "Run",
    "presets",
    "params",
    "simulate",
    "simulate_many",
    "fit",
    "compare",
    "predict",
    "steady",
    "steady_slip",
    "fit_slip",
]


class Run:
    """One run: its columns as NumPy arrays (``run["x"]``), ``columns`` in the tool's order with
    their ``units`` (a dict, SI), the configuration it ran (``config``, a dict), the solver's work
    (``stats``) and its notes."""

    def __init__(self, parts, request=None):
        columns, units, data, stats, notes = parts
        self.columns = list(columns)
        #: Each column's unit (``"m"``, ``"rad/s"``, ``"N m"``, ``"byte"``, ``"-"`` for a ratio).
        self.units = dict(zip(self.columns, units))
        values = np.frombuffer(data, dtype="<f8").reshape(len(self.columns), -1)
        self._data = dict(zip(self.columns, values))
        steps, rejected, rhs_evals = stats
        #: The solver's work: ``steps``, ``rejected``, ``rhs_evals``.
        self.stats = {"steps": steps, "rejected": rejected, "rhs_evals": rhs_evals}
        #: What the run said of itself (clamped requests, held schedules).
        self.notes = list(notes)
        self._request = request
        self._config = None

    @property
    def config(self):
        """The configuration the run used (parameters and solver settings), a dict (None for
        the runs of :func:`predict`, each started from its own segment)."""
        if self._config is None and self._request is not None:
            self._config = json.loads(_native.config(self._request))
        return self._config

    def __getitem__(self, column):
        try:
            return self._data[column]
        except KeyError:
            raise KeyError(f"no column `{column}`; columns: {', '.join(self.columns)}") from None

    def __contains__(self, column):
        return column in self._data

    def __len__(self):
        return len(self._data[self.columns[0]]) if self.columns else 0

    def to_numpy(self):
        """The samples as a 2-D array, one column per name in ``columns``."""
        return np.column_stack([self._data[c] for c in self.columns])

    def to_pandas(self):
        """The samples as a ``pandas.DataFrame`` (pandas must be installed)."""
        import pandas as pd

        return pd.DataFrame({c: self._data[c] for c in self.columns}, columns=self.columns)

    def __repr__(self):
        return f"<tracksim.Run {len(self)} samples of {', '.join(self.columns[:7])}, ...>"


def presets():
    """Every preset: ``name``, ``description`` and the keys a fit calibrates (``calibrate``)."""
    return json.loads(_native.presets_json())


def params():
    """The registry of keys: ``key``, ``unit``, ``default``, ``min``, ``max``, ``description``."""
    return json.loads(_native.params_json())


def _numbers(x):
    if x is None:
        return None
    return np.asarray(x, dtype=float).tolist()


def _request(preset, set=None, soil=None, omega=None, bytes=None, schedule=None, v=None,
             rho=None, t_end=None, out_dt=None, dt=None, integrator=None, ground=None, **extra):
    req = {
        "preset": preset,
        "set": None if set is None else {k: float(x) for k, x in dict(set).items()},
        "soil": soil,
        "omega": _numbers(omega),
        "bytes": _numbers(bytes),
        "schedule": _numbers(schedule),
        "v": None if v is None else float(v),
        "rho": None if rho is None else float(rho),
        "t_end": t_end,
        "out_dt": out_dt,
        "dt": dt,
        "integrator": integrator,
        "ground": ground,
    }
    req.update(extra)
    return json.dumps(req)


def simulate(preset, **kw):
    """Run ``preset`` with keys ``set={key: value}``, ``soil=``, one input (``omega=(wl, wr)``,
    ``bytes=(ch2, ch4)`` or rows ``(t, ch2, ch4)``, ``schedule=`` rows ``(t, w_l, w_r)``, or
    ``v=``, ``rho=``), ``t_end=``, ``out_dt=``, ``integrator=`` and a ground map ``ground=``
    (the dict of ``--ground``). Returns a :class:`Run`."""
    req = _request(preset, **kw)
    return Run(_native.simulate(req), req)


def simulate_many(configs, threads=None):
    """Run every dict of :func:`simulate`'s arguments (``preset`` included) on ``threads``
    threads (every core when ``None``); the runs in the same order."""
    reqs = [_request(**dict(c)) for c in configs]
    return [Run(p, r) for p, r in zip(_native.simulate_many(reqs, threads), reqs)]


def _measured_text(measured):
    """A log as the reader's text: a path, CSV text, a ``pandas.DataFrame``, a dict of columns, a
    NumPy structured array, or a 2-D array of columns ``t, x, y[, psi]``."""
    if isinstance(measured, (str, os.PathLike)) and os.path.exists(measured):
        try:
            _native.check_file_size(os.path.getsize(measured))
            with open(measured, "rb") as f:
                data = f.read()
            text, note = _native.decode_text(data)
        except ValueError as e:
            raise ValueError(f"{os.fspath(measured)}: {e}") from None
        if note:
            warnings.warn(f"{os.fspath(measured)}: {note}", stacklevel=3)
        return text
    if isinstance(measured, str):
        return measured
    if hasattr(measured, "to_csv"):
        return measured.to_csv(index=False)
    if isinstance(measured, np.ndarray) and measured.dtype.names:
        measured = {n: measured[n] for n in measured.dtype.names}
    elif isinstance(measured, np.ndarray) and measured.ndim == 2 and measured.shape[1] in (3, 4):
        names = ["t", "x", "y", "psi"][: measured.shape[1]]
        measured = {n: measured[:, k] for k, n in enumerate(names)}
    if isinstance(measured, dict):
        names = list(measured)
        cols = [np.asarray(measured[n]).ravel() for n in names]
        lines = [",".join(names)]
        lines += [",".join(repr(float(c[i])) for c in cols) for i in range(len(cols[0]))]
        return "\n".join(lines) + "\n"
    raise ValueError(
        "measured: expected a path, CSV text, a pandas DataFrame, a dict of columns or an array "
        "of columns t, x, y[, psi]"
    )


def compare(preset, measured, segment_by=None, drive_from_log=None, align=None, columns=None,
            **kw):
    """The figures of runs of ``preset`` against a log (``measured``: a path, CSV text, a
    DataFrame or a dict of columns). With ``segment_by`` or ``drive_from_log`` every segment's
    ``id``, ``end_error_m``, ``end_yaw_error_rad``, ``rms_m`` and their ``summary``; else the
    time- and path-aligned errors (``trajectory``)."""
    req = _request(preset, segment_by=segment_by, drive_from_log=drive_from_log, align=align,
                   columns=columns, **kw)
    return json.loads(_native.compare(req, _measured_text(measured)))


def predict(preset, measured, segment_by=None, drive_from_log=None, align=None, columns=None,
            **kw):
    """The runs :func:`compare` makes from a log, to look at: a list of ``(id, run, log)`` per
    segment, ``run`` a :class:`Run` and ``log`` a dict of the samples it is compared with
    (``t``, ``x``, ``y`` and ``psi`` where the log has a heading, placed as ``align`` says)."""
    req = _request(preset, segment_by=segment_by, drive_from_log=drive_from_log, align=align,
                   columns=columns, **kw)
    out = []
    for seg, parts, logged, has_heading in _native.predict(req, _measured_text(measured)):
        names = ["t", "x", "y", "psi"] if has_heading else ["t", "x", "y"]
        values = np.frombuffer(logged, dtype="<f8").reshape(len(names), -1)
        out.append((seg, Run(parts), dict(zip(names, values))))
    return out


def fit(preset, measured, free=None, bounds=None, segment_by=None, drive_from_log=None,
        align=None, columns=None, time_offset=None, path_aligned=False, **kw):
    """Calibrate the keys ``free`` (default bounds, or ``bounds={key: (lo, hi)}``; the preset's
    own calibration when ``free`` is ``None`` and it names one) to a log, as ``tracksim fit``:
    one fit over all segments with ``segment_by`` / ``drive_from_log``. Returns the fitted
    values with standard errors and identifiability (``params``), the RMS before and after, and
    with segments their figures and ``summary``."""
    req = _request(
        preset,
        free=None if free is None else list(free),
        bounds=None if bounds is None else {k: list(map(float, b)) for k, b in bounds.items()},
        segment_by=segment_by,
        drive_from_log=drive_from_log,
        align=align,
        columns=columns,
        time_offset=time_offset,
        path_aligned=bool(path_aligned),
        **kw,
    )
    return json.loads(_native.fit(req, _measured_text(measured)))


def steady(preset, **kw):
    """The steady state of ``preset``'s input (or the one given, as in :func:`simulate`)."""
    return json.loads(_native.steady(_request(preset, **kw)))


def steady_slip(preset, table, **kw):
    """Every row's steady state of a table of measured steady-state slip (a path, CSV text or a
    DataFrame with ``omega_l, omega_r, beta_l, beta_r, alpha``; motor speeds ``wheel_l, wheel_r``
    are divided by the gear ratio ``N``), as ``tracksim steady --slip``: ``steady_states`` (one
    dict per row: ``omega_rad_s``, ``u_m_s``, ``v_m_s``, ``w_rad_s``, ``beta_m_s``,
    ``alpha_rad``, ...), ``score`` (the RMS errors ``beta_l_m_s``, ``beta_r_m_s``, ``alpha_rad``
    and the rows counted) and ``notes``."""
    return json.loads(_native.steady_slip(_request(preset, **kw), _measured_text(table)))


def fit_slip(preset, table, free=None, bounds=None, weights=None, **kw):
    """Fit the keys ``free`` to a table of measured steady-state slip (a path, CSV text or a
    DataFrame, as :func:`steady_slip` reads it), ``weights={"beta": ...,
    "alpha": ..., "common": ...}`` as ``--weights``."""
    req = _request(
        preset,
        free=None if free is None else list(free),
        bounds=None if bounds is None else {k: list(map(float, b)) for k, b in bounds.items()},
        weights=weights,
        **kw,
    )
    return json.loads(_native.fit_slip(req, _measured_text(table)))
