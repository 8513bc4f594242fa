"""A wider check of the diagnosis than the test suite: other seeds, other signals, two causes.

Run ``python analyses/diagnosis_check.py``; it writes ``analyses/diagnosis_check.md``.

The cases use the test suite's recipes (``tests/test_diagnosis.py``: the same hidden
effects, sizes drawn from seeded generators, 1-2 % log-normal noise, phase on odd seeds
and for every delay), on seeds the suite does not run:

* **single causes**: the ten kinds of the suite on the published and the calibrated
  liang2008 ``none``, seeds 10-12, transmissibility and apparent mass, 40 points;
* **one measured quantity**: five kinds with only the transmissibility, only the apparent
  mass, or only the impedance measured, 50 points;
* **two causes**: six pairs other than the suite's (other sizes, other elements).

A single cause counts as found when the diagnosis names it first with a held-out gain of
at least 50 % where the effect exceeds twice the noise (and names nothing else where it
does not); two causes when both are among the accepted steps with a cumulative gain of at
least 60 %. For each found single cause the table gives the largest error of a fitted
value, in ln and in units of that value's own 1-sigma uncertainty, and whether the fit is
at least as good as the hidden truth (a global minimum).
"""

from __future__ import annotations

import sys
import time
import zlib
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests"))

import seatss  # noqa: E402
from seatss.analysis.diagnosis import diagnose  # noqa: E402
from seatss.analysis.metrics import model_response  # noqa: E402
from seatss.measured import MeasuredResponse  # noqa: E402
from test_diagnosis import KINDS, base_model, effect_over_noise, hide, hide_causes, synthetic  # noqa: E402

SEEDS = (10, 11, 12)
QUANTITY_KINDS = ("stiffness:kv2", "mass", "sensor-lowpass", "stiffness", "added-mode:pelvis")
PAIRS = (
    (("stiffness:kv2", 0.6), ("sensor-delay", 0.006)),
    (("mass", 0.85), ("sensor-lowpass", 14.0)),
    (("stiffness:k3", 2.0), ("added-mode:pelvis", (5.0, 7.0, 0.2))),
    (("stiffness:kv2", 2.0), ("sensor-delay", 0.009)),
    (("mass", 1.15), ("sensor-lowpass", 9.0)),
    (("stiffness:k4", 0.5), ("added-mode:torso", (4.0, 11.0, 0.25))),
)


def single_causes():
    rows = []
    for parameters in ("published", "calibrated"):
        model = base_model(parameters)
        for kind in KINDS:
            for seed in SEEDS:
                rng = np.random.default_rng([zlib.crc32(f"{parameters}{kind}".encode()), seed])
                truth, cause, values = hide(kind, model, rng)
                noise = rng.uniform(0.01, 0.02)
                phase = kind == "sensor-delay" or bool(seed % 2)
                start = time.perf_counter()
                d = diagnose(model, synthetic(truth, rng, noise, phase), progress=False)
                elapsed = time.perf_counter() - start
                effect = effect_over_noise(truth, model, noise, phase)
                best = d.best
                found = (best.cause == cause and best.gain_percent >= 50) if effect > 2 else best.cause in (cause, "none")
                error = sigmas = None
                global_minimum = None
                if best.cause == cause and effect > 2:
                    errors = {k: abs(np.log(best.parameters[k] / v)) for k, v in values.items()}
                    name = max(errors, key=errors.get)
                    error = errors[name]
                    sigmas = error / best.parameter_log_std[name] if best.parameter_log_std[name] > 0 else np.inf
                    global_minimum = d.rms_error(best.model) <= d.rms_error(truth) + 1e-9
                rows.append({"baseline": parameters, "cause": cause, "seed": seed, "effect": effect,
                             "named": best.cause, "gain": best.gain_percent, "steps": [s.cause for s in d.steps],
                             "found": found, "error": error, "sigmas": sigmas, "global": global_minimum,
                             "seconds": elapsed})
                print(f"single {parameters} {cause} s{seed}: {'found' if found else 'MISSED'}", flush=True)
    return rows


def one_quantity():
    f = np.geomspace(0.5, 20.0, 50)
    rows = []
    for parameters in ("published", "calibrated"):
        model = base_model(parameters)
        for quantities in (("sth",), ("apparent_mass",), ("impedance",)):
            for kind in QUANTITY_KINDS:
                for seed in (0, 1):
                    rng = np.random.default_rng([zlib.crc32(f"{parameters}{kind}{quantities}".encode()), seed])
                    truth, cause, _values = hide(kind, model, rng)
                    noise = rng.uniform(0.01, 0.02)
                    modulus, phases, parts = {}, {}, []
                    for q in quantities:
                        h = model_response(truth, q, f) * np.exp(noise * rng.standard_normal(f.size))
                        if seed:
                            h = h * np.exp(1j * noise * rng.standard_normal(f.size))
                            phases[q] = np.degrees(np.angle(h))
                        modulus[q] = np.abs(h)
                        a, b = model_response(truth, q, f), model_response(model, q, f)
                        parts.append(np.log(np.abs(a) / np.abs(b)) / noise)
                        if seed:
                            parts.append(np.angle(a / b) / noise)
                    effect = float(np.sqrt(np.mean(np.concatenate(parts) ** 2)))
                    d = diagnose(model, MeasuredResponse("one quantity", f, modulus, phase_deg=phases), progress=False)
                    found = (d.best.cause == cause and d.best.gain_percent >= 50) if effect > 2 else \
                        d.best.cause in (cause, "none")
                    rows.append({"baseline": parameters, "quantity": quantities[0], "cause": cause, "seed": seed,
                                 "effect": effect, "named": d.best.cause, "gain": d.best.gain_percent, "found": found})
                    print(f"quantity {parameters} {quantities[0]} {cause} s{seed}: {'found' if found else 'MISSED'}",
                          flush=True)
    return rows


def two_causes():
    rows = []
    for parameters in ("published", "calibrated"):
        model = base_model(parameters)
        for pair in PAIRS:
            truth = hide_causes(model, pair)
            rng = np.random.default_rng(zlib.crc32(f"{pair}{parameters}".encode()))
            start = time.perf_counter()
            d = diagnose(model, synthetic(truth, rng, rng.uniform(0.01, 0.02), phase=True), progress=False)
            elapsed = time.perf_counter() - start
            steps = [s.cause for s in d.steps]
            gain = d.steps[-1].gain_percent if d.steps else 0.0
            found = {c for c, _ in pair} <= set(steps) and gain >= 60
            rows.append({"baseline": parameters, "pair": [c for c, _ in pair], "steps": steps, "gain": gain,
                         "found": found, "seconds": elapsed})
            print(f"pair {parameters} {[c for c, _ in pair]}: {'found' if found else 'MISSED'}", flush=True)
    return rows


def main() -> int:
    start = time.perf_counter()
    single, quantity, pairs = single_causes(), one_quantity(), two_causes()
    lines = ["# A wider check of the diagnosis", "",
             f"Generated by `python analyses/diagnosis_check.py` ({time.perf_counter() - start:.0f} s; see its"
             " docstring for the cases). Seeds, signals and pairs the test suite does not run.", "",
             "| check | cases | found | where the effect exceeds twice the noise |", "|---|---|---|---|",
             f"| single causes (10 kinds x 2 baselines x 3 seeds) | {len(single)} | {sum(r['found'] for r in single)} |"
             f" {sum(r['effect'] > 2 for r in single)} cases |",
             f"| one measured quantity (STH, apparent mass or impedance) | {len(quantity)} |"
             f" {sum(r['found'] for r in quantity)} | {sum(r['effect'] > 2 for r in quantity)} cases |",
             f"| two causes | {len(pairs)} | {sum(r['found'] for r in pairs)} | all |", "",
             "## Single causes", "",
             "Largest error of a fitted value: |ln(fitted / true)|, and the same over that value's own 1-sigma"
             " uncertainty (from the Jacobian at the fit). \"global\": the fit's RMS error is at most the hidden"
             " truth's.", "",
             "| baseline | cause | seed | effect / noise | named first | gain | found | largest error (ln) |"
             " in sigmas | global | time |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in single:
        error = "-" if r["error"] is None else f"{r['error']:.3f}"
        sigmas = "-" if r["sigmas"] is None else f"{r['sigmas']:.1f}"
        glob = "-" if r["global"] is None else ("yes" if r["global"] else "no")
        lines.append(f"| {r['baseline']} | {r['cause']} | {r['seed']} | {r['effect']:.1f} | {r['named']} |"
                     f" {r['gain']:.0f} % | {'yes' if r['found'] else 'NO'} | {error} | {sigmas} | {glob} |"
                     f" {r['seconds']:.1f} s |")
    lines += ["", "## One measured quantity", "",
              "| baseline | quantity | cause | seed | effect / noise | named first | gain | found |",
              "|---|---|---|---|---|---|---|---|"]
    for r in quantity:
        lines.append(f"| {r['baseline']} | {r['quantity']} | {r['cause']} | {r['seed']} | {r['effect']:.1f} |"
                     f" {r['named']} | {r['gain']:.0f} % | {'yes' if r['found'] else 'NO'} |")
    lines += ["", "## Two causes", "", "| baseline | hidden | accepted steps | cumulative gain | found | time |",
              "|---|---|---|---|---|---|"]
    for r in pairs:
        lines.append(f"| {r['baseline']} | {', '.join(r['pair'])} | {', '.join(r['steps'])} | {r['gain']:.0f} % |"
                     f" {'yes' if r['found'] else 'NO'} | {r['seconds']:.1f} s |")
    (HERE / "diagnosis_check.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines[:10]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
