"""Two checks of the comfort evaluation, printed: the phonometry agreement and gravity offsets.

Run ``python analyses/comfort_checks.py``. It prints, as JSON:

* **phonometry**: for each reference record of ``tests/reference_values.py`` (the values
  phonometry 3.3.0 gave, stored there by ``analyses/phonometry_reference.py``), the largest
  relative difference of seatss's a_w, VDV, MTVV, MSDV and crest factor (and a_v, A(8)),
  evaluated from rest (the default) and settled. phonometry weights circularly (in the
  frequency domain), which a settled start reproduces. From rest, the filters start at
  zero, so the MTVV and crest factor of the steady sine hold the start-up overshoot, and
  the MSDV, whose Wf weighting (0.1-0.6 Hz) settles over tens of seconds, differs on
  records of minutes: those are printed apart, per record.
* **offsets**: ``seatss comfort --json`` on the same seeded noise written with and without
  a constant offset (+1 g and -1 g in m/s^2, and +1 g in a column in g), for three seeds:
  the largest relative difference of a_w, VDV and MTVV, and the offset the command reports.
"""

from __future__ import annotations

import contextlib
import io
import json
import sys
import tempfile
import warnings
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests"))

from reference_values import COMFORT_REFERENCE_RECORDS, PHONOMETRY_COMFORT, comfort_reference_record  # noqa: E402
from seatss.cli import main  # noqa: E402
from seatss.iso2631 import CrestFactorWarning, evaluate_axes  # noqa: E402
from seatss.iso2631.assessment import evaluation_constant  # noqa: E402

#: Sampling rate of the offset files (Hz) and their length (s).
FS_HZ = 1000.0
DURATION_S = 120.0
KEYS = ("a_w", "vdv", "mtvv", "msdv", "crest_factor")


def phonometry_agreement() -> dict:
    """Largest relative difference from phonometry, per start (from rest, settled)."""
    out = {}
    for settled in (False, True):
        worst: dict[str, float] = {}
        start_up: dict[str, float] = {}
        msdv_start: dict[str, float] = {}
        for name in COMFORT_REFERENCE_RECORDS:
            fs, axes = comfort_reference_record(name)
            n = next(iter(axes.values())).size
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", CrestFactorWarning)   # the shock record: intended
                ours = evaluate_axes(np.arange(n) / fs, axes, settled=settled)
            ref = PHONOMETRY_COMFORT[name]
            pairs = [(key, values[key], ref[axis][key]) for axis, values in ours["axes"].items() for key in KEYS]
            if "a_v" in ref:
                pairs += [("a_v", ours["a_v"], ref["a_v"]), ("a8", ours["health"]["a8"], ref["a8"])]
            for key, value, reference in pairs:
                if not settled and key == "msdv":
                    bucket, key = msdv_start, f"{name} ({n / fs:.0f} s)"
                elif not settled and name == "sine" and key in ("mtvv", "crest_factor"):
                    bucket = start_up
                else:
                    bucket = worst
                bucket[key] = max(bucket.get(key, 0.0), abs(value / reference - 1))
        out["settled" if settled else "from rest"] = {
            "largest relative difference": {k: float(f"{v:.3g}") for k, v in worst.items()},
            **({"steady sine, start-up overshoot": {k: float(f"{v:.3g}") for k, v in start_up.items()},
                "msdv per record (Wf start-up; record length)": {k: float(f"{v:.3g}") for k, v in msdv_start.items()}}
               if not settled else {})}
    return out


def _comfort_json(path: Path) -> dict:
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        status = main(["comfort", str(path), "--json"])
    if status != 0:
        raise RuntimeError(f"seatss comfort {path} exited {status}: {stderr.getvalue()}")
    return json.loads(stdout.getvalue())


def _write(path: Path, t: np.ndarray, z: np.ndarray, header: str) -> Path:
    np.savetxt(path, np.column_stack([t, z]), fmt=["%.3f", "%.7f"], delimiter=",", header=header, comments="")
    return path


def offset_agreement() -> dict:
    """The same noise with and without offsets, through the command line."""
    n = int(DURATION_S * FS_HZ)
    t = np.arange(n) / FS_HZ
    g = float(evaluation_constant("recording", "standard_gravity_m_s2"))       # the g the reader uses
    cases = {"+1 g (m/s^2)": (g, 1.0, "time_s,az"), "-1 g (m/s^2)": (-g, 1.0, "time_s,az"),
             "+1 g (column in g)": (g, g, "time_s,az [g]")}
    out = {}
    with tempfile.TemporaryDirectory() as folder:
        for seed in (1, 2, 3):
            z = 0.3 * np.random.default_rng(seed).standard_normal(n)
            plain = _comfort_json(_write(Path(folder) / "plain.csv", t, z, "time_s,az"))["axes"]["az"]
            for label, (offset, scale, header) in cases.items():
                lifted = _comfort_json(_write(Path(folder) / "lifted.csv", t, (z + offset) / scale, header))["axes"]["az"]
                row = out.setdefault(label, {"largest relative difference": 0.0, "offset removed (m/s^2)": []})
                row["largest relative difference"] = max(row["largest relative difference"],
                                                         *(abs(lifted[k] / plain[k] - 1) for k in ("a_w", "vdv", "mtvv")))
                row["offset removed (m/s^2)"].append(round(lifted["offset_removed_m_s2"], 4))
    for row in out.values():
        row["largest relative difference"] = float(f"{row['largest relative difference']:.3g}")
    return out


def main_checks() -> None:
    print(json.dumps({"phonometry": phonometry_agreement(), "offsets": offset_agreement()}, indent=2))


if __name__ == "__main__":
    main_checks()
