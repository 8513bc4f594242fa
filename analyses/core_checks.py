"""Print the core issue's acceptance figures for every model and posture.

Run ``python analyses/core_checks.py``. Each figure is measured here, from the
installed package; the tests assert the same physics.
"""

from __future__ import annotations

import math

import numpy as np

import seatss
from seatss.analysis.responses import ModalEvaluator
from seatss.mechanics import Contact, Cushion, Mechanism, RigidBody, assemble, static_support_forces
from seatss.systems import build_statespace


def series_unit_error() -> float:
    """Largest relative gap of one mass on a series unit to the paper's equation (1), 0.1-100 Hz."""
    m, k, c, ks, cs = 20.0, 36000.0, 14.7, 36150.0, 178.5
    body = RigidBody("mass", m, 0.0, (0.0, 0.2), dofs=("z",))
    unit = Contact("C", "mass", "seat_pan", (0.0, 0.0), math.pi / 2, k, c, 0.0, 0.0, Cushion(ks, cs, 0.0, 0.0))
    sys = build_statespace(assemble(Mechanism((body,), (unit,))), ("mass", (0.0, 0.2)))
    f = np.logspace(-1, 2, 301)
    s = 2j * np.pi * f
    force = (k + s * c) * (ks + s * cs) / ((k + ks) + s * (c + cs))
    h = seatss.freqresp(sys, f)
    sth = h[sys.output_labels.index("sth_acc_z"), 0]
    am = h[sys.output_labels.index("seat_pan_force_z"), 0]
    ref = force / (m * s**2 + force)
    return float(max(np.max(np.abs(sth - ref) / np.abs(ref)), np.max(np.abs(am - m * ref) / np.abs(m * ref))))


def model_rows():
    f_band = np.logspace(-1, 2, 2000)
    for name in seatss.available_models():
        for posture in seatss.load_model(name).postures:
            m = seatss.load_model(name, posture=posture)
            sos = m.matrices()
            static = static_support_forces(sos)["seat_pan"][1]
            t05 = abs(seatss.transmissibility(m, [0.05])[0])
            a05 = abs(seatss.apparent_mass(m, [0.05])[0])
            poles = np.abs(m.statespace().poles())
            slowest = float(np.min(poles[poles > 1e-9])) / (2 * np.pi)
            f_static = min(0.05, slowest / 20)
            a_static = abs(seatss.apparent_mass(m, [f_static])[0])
            z_all = seatss.impedance(m, f_band, support="all").real.min()
            z_pan = seatss.impedance(m, f_band, support="seat_pan")
            sym = max(np.abs(x - x.T).max() / max(np.abs(x).max(), 1e-300)
                      for x in (sos.mass, sos.damping, sos.stiffness))
            sys = m.statespace()
            fj = np.array([0.1, 1.0, 5.2, 20.0, 100.0])
            direct = np.stack([sys(2j * np.pi * x) for x in fj], axis=-1)
            o = sys.output_labels
            gap = max(
                np.max(np.abs(seatss.transmissibility(m, fj) - direct[o.index("sth_acc_z"), 0])
                       / np.abs(direct[o.index("sth_acc_z"), 0])),
                np.max(np.abs(seatss.apparent_mass(m, fj) - direct[o.index("seat_pan_force_z"), 0])
                       / np.abs(direct[o.index("seat_pan_force_z"), 0])),
            )
            yield (f"{name:9s} {posture:10s} states {sys.nstates:2d}  T(0.05)={t05:.4f}  "
                   f"AM(0.05)={a05:6.2f} kg vs static {static:6.2f} kg ({100 * (a05 / static - 1):+.2f} %)  "
                   f"slowest pole {slowest:.4f} Hz -> AM({f_static:.2g} Hz)={a_static:6.2f} kg "
                   f"({100 * (a_static / static - 1):+.2f} %)  min Re Z all {z_all:.3g} N s/m, "
                   f"seat pan {z_pan.real.min():.3g} at {f_band[z_pan.real.argmin()]:.2f} Hz  "
                   f"asym {sym:.1e}  |sys(jw)-resp| {gap:.1e}  "
                   f"modal channels {int(ModalEvaluator(sys).modal_channels.sum())}/{sys.noutputs * sys.ninputs}")


def main() -> None:
    print(f"series unit vs equation (1), 0.1-100 Hz: max relative error {series_unit_error():.2e}")
    for row in model_rows():
        print(row)
    p = seatss.principal_mode(seatss.undamped_modes(seatss.load_model("liang2008", posture="none")))
    print(f"liang2008 none: undamped principal mode {p.frequency_hz:.3f} Hz (paper 5.67 Hz), "
          f"effective vertical mass {p.effective_vertical_mass_kg:.1f} kg")


if __name__ == "__main__":
    main()
