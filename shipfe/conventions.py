"""Conventions that hold everywhere in shipfe, as constants.

* Units: SI inside (m, kg, s, N, Pa).  ``omega`` is in rad/s, ``freq_hz`` in Hz.
  US customary units are converted only at the edges, with the explicit factors below.
* Ship axes: x forward, y to port, z up; origin at the aft perpendicular, on the
  centreline, at the baseline.
* Degrees of freedom: six per node, in the order ux, uy, uz, rx, ry, rz.
* Harmonic quantities are complex amplitudes: q(t) = Re(q_hat exp(+i omega t)); a phase
  angle is arg(q_hat) in degrees.  (Capytaine uses exp(-i omega t): its amplitudes are the
  complex conjugates of ours.)  Amplitudes are single (peak) amplitudes unless a name
  says ``double``.
"""
from __future__ import annotations

DOF_NAMES: tuple[str, ...] = ("ux", "uy", "uz", "rx", "ry", "rz")
DOFS_PER_NODE: int = 6

#: standard gravity, m/s^2
GRAVITY: float = 9.80665
#: sea water density, kg/m^3 (ITTC 15 degC)
RHO_SEAWATER: float = 1025.0
#: fresh water density, kg/m^3
RHO_FRESHWATER: float = 1000.0

# --- explicit unit converters (multiply a value in the named unit to get SI) ---
INCH: float = 0.0254                    # m
FOOT: float = 0.3048                    # m
MIL: float = 2.54e-5                    # m (one thousandth of an inch)
LBF: float = 4.4482216152605            # N
LBF_S2_PER_IN: float = LBF / INCH       # kg (the US mass unit of in-lbf-s decks)

#: consistent unit systems of input decks: name -> (metres per length unit, newtons per force
#: unit); time in s, mass unit = force s^2 / length
UNIT_SYSTEMS: dict[str, tuple[float, float]] = {
    "si": (1.0, 1.0),            # m, N, kg, s, Pa
    "mm-N-t": (1e-3, 1.0),       # mm, N, tonne, s, MPa
    "in-lbf-s": (INCH, LBF),     # inch, lbf, lbf s^2/in, s, psi
    "ft-lbf-s": (FOOT, LBF),     # foot, lbf, slug, s
}
PSI: float = LBF / INCH**2              # Pa
LONG_TON: float = 1016.0469088          # kg
LONG_TON_FORCE: float = LONG_TON * GRAVITY  # N
G_ACCEL: float = GRAVITY                # m/s^2 per g


def dof_index(name: str) -> int:
    """Index 0..5 of a DOF name (``"ux"`` ... ``"rz"``); raises ValueError naming the choices."""
    try:
        return DOF_NAMES.index(name.lower())
    except ValueError:
        raise ValueError(f"unknown DOF name {name!r}; expected one of {', '.join(DOF_NAMES)}") from None
