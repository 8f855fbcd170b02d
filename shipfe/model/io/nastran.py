"""Reader of NASTRAN bulk data (``.bdf``, ``.dat``, ``.nas``) into a :class:`~shipfe.model.Model`.

A typed-field reader for the subset of bulk data that a vibration model needs.  Small
(8-character), large (16-character, ``GRID*``) and free (comma) fields, tabs, ``$``
comments, continuation lines (``+``, ``*`` or blank first field) and ``INCLUDE`` (relative to
the including file) are understood.  Executive and case control ahead of ``BEGIN BULK`` are
skipped, except ``SPC = n`` which selects the constraint set.

Supported cards
---------------

+---------------------------+-------------------------------------------------------------+
| card                      | becomes                                                     |
+===========================+=============================================================+
| GRID (CP, CD, PS), GRDSET | nodes in basic axes; PS as constraints                      |
| CORD2R, CORD2C, CORD2S    | coordinate systems (any RID chain)                          |
| CQUAD4, CTRIA3 + PSHELL   | shell4 / shell3, ``ShellSection`` (MID1 = MID2, 12I/T^3 = 1) |
| CBAR + PBAR / PBARL       | beam2, ``BeamSection`` (I1 -> Iz, I2 -> Iy, K1 -> ky, K2 -> kz)|
| CBEAM + PBEAM / PBEAML    | beam2 (uniform only), ``BeamSection``                       |
| BAROR, BEAMOR             | default property and orientation of CBAR / CBEAM            |
| CROD + PROD, CONROD       | bar2 (``BarSection``); torsion J as a rotational spring when |
|                           | the rod lies along a global axis                            |
| CELAS1 + PELAS, CELAS2    | per-DOF springs (same component at both ends, or grounded)  |
| CMASS2                    | grounded translational mass on one component (added mass)   |
| CONM2                     | point mass with offset and inertia (CID 0, -1 or a CORD2x)  |
| MAT1                      | ``Material`` (the missing one of E, G, NU from the other two)|
| SPC, SPC1, SPCADD         | homogeneous single-point constraints of the selected set    |
| PARAM WTMASS              | multiplies every mass (rho, NSM, CONM2); recorded in meta   |
| RBE2                      | rigid links (u = T q elimination), CM components per GMi     |
+---------------------------+-------------------------------------------------------------+

PBARL / PBEAML shapes: ROD, TUBE, TUBE2, BAR, BOX and the doubly symmetric I, with the
dimension conventions of the NASTRAN element library (element y up, z across).

What is not read
----------------
Cards that change neither K, M nor the constraints of a modal model (loads, output and
analysis control, design and aero cards, damping, other PARAMs) are dropped with one
:class:`~shipfe.errors.IgnoredInputWarning` per card type and its count.  Every other card
(MFLUID, CQUAD8, CHEXA, RBE3, MPC, CBUSH, CMASS1/3/4, PCOMP, ...) is taken to change the physics:
an :class:`~shipfe.errors.InputFormatError` unless ``skip`` names it.  Beam offsets, pin flags,
shell offsets, tapered beams and enforced displacements are errors too.

All problems of a deck (malformed fields, duplicate IDs, missing nodes, properties,
materials or coordinate systems, unsupported physics) are collected and raised as ONE
InputFormatError listing each with its file and line.

Units: NASTRAN has none; ``units`` names the deck's consistent system and the reader converts
to SI (see ``UNIT_SYSTEMS``).  NASTRAN's default mass is lumped (PARAM COUPMASS); the reader
records ``model.meta["nastran_coupmass"]`` but the choice of mass matrix stays with the analysis.
"""
from __future__ import annotations

import os
import re
import warnings
from collections import Counter, defaultdict
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Union

import numpy as np

from ...conventions import UNIT_SYSTEMS
from ...errors import IgnoredInputWarning, InputFormatError, ShipfeWarning
from ..model import GROUND, Model
from ..properties import BarSection, BeamSection, Material, ShellSection


class MassScaledWarning(ShipfeWarning):
    """PARAM WTMASS multiplied the masses of a NASTRAN deck."""


#: cards without effect on K, M or the constraints of a modal model (dropped with a warning)
IGNORED_CARDS: frozenset[str] = frozenset("""
EIGRL EIGR EIGB EIGC USET USET1 SUPORT SUPORT1 FORCE FORCE1 FORCE2 MOMENT MOMENT1 MOMENT2 PLOAD PLOAD1
PLOAD2 PLOAD4 GRAV LOAD DLOAD RLOAD1 RLOAD2 TLOAD1 TLOAD2 DAREA DPHASE DELAY FREQ FREQ1 FREQ2 FREQ3
FREQ4 FREQ5 TSTEP TSTEPNL TABLED1 TABLED2 TABLED3 TABLED4 TABDMP1 TABLEM1 TABLES1 TEMP TEMPD NLPARM
PLOTEL DTI MATS1 MAT4 MAT5 ACCEL ACCEL1 RFORCE SPCD DESVAR DRESP1 DRESP2 DCONSTR DVPREL1 DVPREL2
DOPTPRM DEQATN DCONADD DLINK MONPNT1 MONPNT3 SET1 SET3 AEROS AERO CAERO1 PAERO1 SPLINE1 SPLINE2
AESTAT AESURF TRIM FLUTTER FLFACT MKAERO1 MKAERO2 CDAMP1 CDAMP2 PDAMP CVISC PVISC NLRGAP ECHOON ECHOOFF
""".split())

_SHELL_CARDS = {"CQUAD4": 4, "CTRIA3": 3}
_ELEMENT_CARDS = ("CQUAD4", "CTRIA3", "CBAR", "CBEAM", "CROD", "CONROD", "CELAS1", "CELAS2", "CONM2", "CMASS2",
                  "RBE2")
_PROPERTY_CARDS = ("PSHELL", "PBAR", "PBARL", "PBEAM", "PBEAML", "PROD", "PELAS")
_HANDLED = frozenset(_ELEMENT_CARDS + _PROPERTY_CARDS + (
    "GRID", "GRDSET", "CORD2R", "CORD2C", "CORD2S", "MAT1", "SPC", "SPC1", "SPCADD", "PARAM",
    "BAROR", "BEAMOR", "ENDDATA"))

_INT = re.compile(r"^[+-]?\d+$")
_REAL = re.compile(r"^([+-]?(?:\d+\.\d*|\.\d+|\d+))(?:[ED]?([+-]?\d+))?$")


@dataclass
class Card:
    """One bulk data entry: name, data fields (field 2 of the first line is ``fields[0]``;
    eight per logical line), file and first line number."""

    name: str
    fields: list[str]
    path: str
    line: int

    def where(self) -> str:
        return f"{self.path}:{self.line} {self.name}"

    def raw(self, i: int) -> str:
        return self.fields[i] if i < len(self.fields) else ""


class _Problems:
    """Collects every problem of a deck; raised once at the end."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.items: list[str] = []

    def add(self, card: Card | None, message: str) -> None:
        self.items.append(f"{card.where()}: {message}" if card is not None else message)

    def raise_if_any(self) -> None:
        if self.items:
            n = len(self.items)
            shown = self.items[:200]
            more = f"\n  ... and {n - 200} more" if n > 200 else ""
            raise InputFormatError(f"{n} problem(s) in the NASTRAN deck:\n  - " + "\n  - ".join(shown) + more,
                                   path=self.path)


_REQUIRED = object()


class _Fields:
    """Typed field access that records problems (field number as NASTRAN counts it)."""

    def __init__(self, problems: _Problems) -> None:
        self.p = problems

    def _bad(self, card: Card, i: int, what: str, expected: str) -> None:
        line = i // 8
        self.p.add(card, f"field {i % 8 + 2}{f' of continuation {line}' if line else ''} ({what}) = "
                         f"{card.raw(i)!r} is not {expected}")

    def int(self, card: Card, i: int, what: str, default=_REQUIRED):
        s = card.raw(i).strip()
        if not s:
            if default is _REQUIRED:
                self.p.add(card, f"field {i % 8 + 2} ({what}) is required")
                return 0
            return default
        if _INT.match(s):
            return int(s)
        self._bad(card, i, what, "an integer")
        return 0

    def real(self, card: Card, i: int, what: str, default=_REQUIRED):
        s = card.raw(i).strip().upper()
        if not s:
            if default is _REQUIRED:
                self.p.add(card, f"field {i % 8 + 2} ({what}) is required")
                return 0.0
            return default
        m = _REAL.match(s)
        if m:
            try:
                return float(m.group(1) + (f"e{m.group(2)}" if m.group(2) else ""))
            except ValueError:
                pass
        self._bad(card, i, what, "a real number")
        return 0.0

    def int_or_real(self, card: Card, i: int, what: str):
        s = card.raw(i).strip()
        if not s:
            return None
        if _INT.match(s):
            return int(s)
        return self.real(card, i, what)

    def string(self, card: Card, i: int, what: str, default: str = "") -> str:
        return card.raw(i).strip().upper() or default


# ----------------------------------------------------------------------------------------------
# lines -> cards
# ----------------------------------------------------------------------------------------------
def _read_text(path: Path) -> list[str]:
    return path.read_text(encoding="latin-1").splitlines()


def _split_line(text: str) -> tuple[str, list[str], bool]:
    """(first field, data fields, large) of one physical line; free field by commas."""
    if "," in text:
        parts = [p.strip() for p in text.split(",")]
        first = parts[0]
        large = first.endswith("*") and len(first) > 1 or first == "*"
        per = 4 if large else 8
        data: list[str] = []
        rest = parts[1:]
        while rest:                       # NASTRAN free field: 10 fields per virtual line
            chunk, rest = rest[:per], rest[per + 1:]
            data += chunk + [""] * (per - len(chunk))
        return first, data, large
    first = text[:8].strip()
    large = first.endswith("*")
    if large:
        body = text[8:72].ljust(64)
        return first, [body[16 * k:16 * k + 16].strip() for k in range(4)], True
    body = text[8:72].ljust(64)
    return first, [body[8 * k:8 * k + 8].strip() for k in range(8)], False


class _Deck:
    """The cards of a deck with INCLUDEs expanded, and the SPC sets named in case control."""

    def __init__(self, path: Path, problems: _Problems) -> None:
        self.problems = problems
        self.cards: list[Card] = []
        self.case_spc: list[int] = []
        lines = _read_text(path)
        start = 0
        for k, raw in enumerate(lines):
            if re.match(r"^\s*BEGIN\s+(BULK|SUPER)", raw, re.I):
                start = k + 1
                for cl in lines[:k]:
                    m = re.match(r"^\s*SPC\s*=\s*(\d+)", cl.split("$")[0], re.I)
                    if m:
                        self.case_spc.append(int(m.group(1)))
                break
        self._lines(path, lines, start, depth=0)

    def _lines(self, path: Path, lines: list[str], start: int, depth: int) -> None:
        current: Card | None = None
        k = start
        while k < len(lines):
            lineno = k + 1
            text = lines[k].expandtabs(8)
            k += 1
            if "$" in text:
                text = text[:text.index("$")]
            if not text.strip():
                continue
            if text.lstrip().upper().startswith("INCLUDE"):
                current = self._flush(current)
                spec = text.lstrip()[7:]
                while spec.count("'") < 2 and k < len(lines):   # a quoted name continued on next lines
                    spec += lines[k].strip()
                    k += 1
                self._include(path, spec.strip(), lineno, depth)
                continue
            first, data, large = _split_line(text)
            if first.upper().startswith("ENDDATA"):
                self._flush(current)
                return
            if not first or first[0] in "+*":
                if current is None:
                    self.problems.add(None, f"{path}:{lineno}: continuation line without a card before it")
                else:
                    current.fields += data
                continue
            current = self._flush(current)
            name = first.rstrip("*").upper()
            current = Card(name, list(data), str(path), lineno)
        self._flush(current)

    def _flush(self, card: Card | None) -> None:
        if card is not None:
            self.cards.append(card)
        return None

    def _include(self, path: Path, spec: str, lineno: int, depth: int) -> None:
        name = spec.strip().strip("'\"").strip()
        target = (path.parent / name) if not os.path.isabs(name) else Path(name)
        if depth > 20:
            self.problems.add(None, f"{path}:{lineno}: INCLUDE nested deeper than 20 (a loop?)")
            return
        if not target.exists():
            self.problems.add(None, f"{path}:{lineno}: INCLUDE file {str(target)!r} does not exist")
            return
        self._lines(target, _read_text(target), 0, depth + 1)


# ----------------------------------------------------------------------------------------------
# coordinate systems
# ----------------------------------------------------------------------------------------------
@dataclass
class _Coord:
    kind: str               # "R", "C", "S"
    origin: np.ndarray      # (3,) in basic
    T: np.ndarray           # (3, 3), columns = local axes in basic

    def to_basic(self, x: np.ndarray) -> np.ndarray:
        """(n, 3) coordinates in this system -> basic."""
        return self.origin + self.local_rect(x) @ self.T.T

    def local_rect(self, x: np.ndarray) -> np.ndarray:
        x = np.atleast_2d(x)
        if self.kind == "R":
            return x
        r, a = x[:, 0], np.radians(x[:, 1])
        if self.kind == "C":
            return np.stack([r * np.cos(a), r * np.sin(a), x[:, 2]], 1)
        p = np.radians(x[:, 2])
        return np.stack([r * np.sin(a) * np.cos(p), r * np.sin(a) * np.sin(p), r * np.cos(a)], 1)

    def frames(self, basic: np.ndarray) -> np.ndarray:
        """(n, 3, 3) displacement frames (columns = local directions in basic) at basic points."""
        basic = np.atleast_2d(basic)
        n = len(basic)
        if self.kind == "R":
            return np.broadcast_to(self.T, (n, 3, 3)).copy()
        loc = (basic - self.origin) @ self.T           # rectangular coordinates in this system
        theta_xy = np.arctan2(loc[:, 1], loc[:, 0])
        c, s = np.cos(theta_xy), np.sin(theta_xy)
        z0, o1 = np.zeros(n), np.ones(n)
        if self.kind == "C":
            e = np.stack([np.stack([c, s, z0], 1), np.stack([-s, c, z0], 1), np.stack([z0, z0, o1], 1)], 2)
        else:
            rho = np.hypot(loc[:, 0], loc[:, 1])
            th = np.arctan2(rho, loc[:, 2])
            st, ct = np.sin(th), np.cos(th)
            e = np.stack([np.stack([st * c, st * s, ct], 1), np.stack([ct * c, ct * s, -st], 1),
                          np.stack([-s, c, z0], 1)], 2)
        return np.einsum("ij,njk->nik", self.T, e)


_BASIC = _Coord("R", np.zeros(3), np.eye(3))


def _resolve_coords(raw: dict[int, tuple[Card, str, int, np.ndarray]], problems: _Problems) -> dict[int, _Coord]:
    """CORD2x (RID chains in any order) -> systems in basic axes."""
    out: dict[int, _Coord] = {0: _BASIC}
    pending = dict(raw)
    while pending:
        progress = False
        for cid, (card, kind, rid, abc) in list(pending.items()):
            if rid not in out:
                continue
            ref = out[rid]
            a, b, c = ref.to_basic(abc)
            e3 = b - a
            v = c - a
            n3 = np.linalg.norm(e3)
            if n3 == 0:
                problems.add(card, "points A and B coincide")
                out[cid] = _BASIC
            else:
                e3 = e3 / n3
                e1 = v - (v @ e3) * e3
                n1 = np.linalg.norm(e1)
                if n1 <= 1e-12 * max(np.linalg.norm(v), 1.0):
                    problems.add(card, "point C lies on the z axis (A-B)")
                    out[cid] = _BASIC
                else:
                    e1 = e1 / n1
                    out[cid] = _Coord(kind, a, np.stack([e1, np.cross(e3, e1), e3], 1))
            del pending[cid]
            progress = True
        if not progress:
            for cid, (card, _, rid, _) in pending.items():
                known = rid in raw
                problems.add(card, f"reference system RID {rid} " +
                             ("is part of a loop of references" if known else "is not defined"))
            break
    return out


# ----------------------------------------------------------------------------------------------
# beam library sections
# ----------------------------------------------------------------------------------------------
#: number of dimensions of each supported PBARL / PBEAML shape
SHAPE_DIMS: dict[str, int] = {"ROD": 1, "TUBE": 2, "TUBE2": 2, "BAR": 2, "BOX": 4, "I": 6}


def library_section(shape: str, d: list[float]) -> tuple[float, float, float, float, float, float]:
    """(A, I1, I2, J, K1, K2) of a PBARL / PBEAML shape; I1 about element z (bending in plane 1),
    I2 about element y, K1 / K2 shear area factors in planes 1 / 2.  Dimension order of the
    NASTRAN element library (y up, z across):

    ROD r; TUBE r_o, r_i; TUBE2 r_o, t; BAR DIM1 = width (z), DIM2 = height (y);
    BOX DIM1 = width, DIM2 = height, DIM3 = wall thickness of top/bottom, DIM4 = of the sides;
    I DIM1 = height, DIM2/DIM3 = bottom/top flange width, DIM4 = web, DIM5/DIM6 = bottom/top
    flange thickness (doubly symmetric only).

    J: circle pi r^4/2; rectangle Roark Table 10.7 case 4; box Bredt 4 A_m^2 / sum(s/t);
    open I sum(b t^3)/3.  Shear factors: ROD 0.9, the value that reproduces NASTRAN's own
    frequencies of the beam_modes reference deck to 5 digits; TUBE Cowper (1966) for a hollow
    circle at nu = 0.3; BAR 5/6; BOX and I the area of the walls parallel to the shear over A
    (5/6 of the flanges of an I for shear across).  NASTRAN's factors for shapes other than ROD
    were not checked against NASTRAN.
    """
    if shape == "ROD":
        r = d[0]
        I = np.pi * r**4 / 4
        return np.pi * r**2, I, I, 2 * I, 0.9, 0.9
    if shape in ("TUBE", "TUBE2"):
        ro = d[0]
        ri = d[1] if shape == "TUBE" else d[0] - d[1]
        if not 0 <= ri < ro:
            raise ValueError(f"inner radius {ri} must be in [0, outer radius {ro})")
        I = np.pi * (ro**4 - ri**4) / 4
        m2, nu = (ri / ro) ** 2, 0.3
        k = 6 * (1 + nu) * (1 + m2) ** 2 / ((7 + 6 * nu) * (1 + m2) ** 2 + (20 + 12 * nu) * m2)
        return np.pi * (ro**2 - ri**2), I, I, 2 * I, k, k
    if shape == "BAR":
        b, h = d
        a, c = max(b, h), min(b, h)
        J = a * c**3 * (1 / 3 - 0.21 * (c / a) * (1 - (c / a) ** 4 / 12))
        return b * h, b * h**3 / 12, h * b**3 / 12, J, 5 / 6, 5 / 6
    if shape == "BOX":
        b, h, t_tb, t_side = d
        bi, hi = b - 2 * t_side, h - 2 * t_tb
        if bi <= 0 or hi <= 0:
            raise ValueError("walls thicker than half the outer size")
        A = b * h - bi * hi
        J = 4 * ((b - t_side) * (h - t_tb)) ** 2 / (2 * (b - t_side) / t_tb + 2 * (h - t_tb) / t_side)
        return (A, (b * h**3 - bi * hi**3) / 12, (h * b**3 - hi * bi**3) / 12, J,
                min(2 * h * t_side / A, 1.0), min(2 * b * t_tb / A, 1.0))
    if shape == "I":
        h, b1, b2, tw, t1, t2 = d
        if not (np.isclose(b1, b2) and np.isclose(t1, t2)):
            raise ValueError("only the doubly symmetric I (DIM2 = DIM3, DIM5 = DIM6) is supported")
        b, tf = b1, t1
        hw = h - 2 * tf
        if hw <= 0:
            raise ValueError("flanges thicker than half the height")
        A = 2 * b * tf + hw * tw
        I1 = (b * h**3 - (b - tw) * hw**3) / 12
        I2 = (2 * tf * b**3 + hw * tw**3) / 12
        return A, I1, I2, (2 * b * tf**3 + hw * tw**3) / 3, min(h * tw / A, 1.0), min(5 / 6 * 2 * b * tf / A, 1.0)
    raise ValueError(f"shape {shape!r} is not supported; supported: {', '.join(SHAPE_DIMS)}")


# ----------------------------------------------------------------------------------------------
# the reader
# ----------------------------------------------------------------------------------------------
def _thru_list(f: _Fields, card: Card, start: int, what: str) -> list[int]:
    """Integers from field ``start`` on, with ``a THRU b`` ranges."""
    out: list[int] = []
    i, n = start, len(card.fields)
    while i < n:
        s = card.raw(i).strip().upper()
        if not s:
            i += 1
            continue
        if s == "THRU":
            a = out[-1] if out else None
            b = f.int(card, i + 1, what)
            if a is None or b < a:
                f.p.add(card, f"bad THRU range ending at {b}")
            else:
                out += list(range(a + 1, b + 1))
            i += 2
            continue
        out.append(f.int(card, i, what))
        i += 1
    return out


class _BdfReader:
    def __init__(self, path: Path, units: str, skip: set[str] | bool, spc_set: int | None) -> None:
        if units not in UNIT_SYSTEMS:
            raise InputFormatError(f"unknown unit system {units!r}; known: {', '.join(UNIT_SYSTEMS)}", path=str(path))
        self.path = path
        self.units = units
        self.skip = skip
        self.spc_set = spc_set
        self.p = _Problems(str(path))
        self.f = _Fields(self.p)

    def _skipped(self, name: str) -> bool:
        return self.skip is True or (isinstance(self.skip, set) and name in self.skip)

    # ------------------------------------------------------------------------------------------
    def read(self) -> Model:
        deck = _Deck(self.path, self.p)
        by_name: dict[str, list[Card]] = defaultdict(list)
        for c in deck.cards:
            by_name[c.name].append(c)
        ignored, skipped = Counter(), Counter()
        for name, cards in by_name.items():
            if name in _HANDLED:
                continue
            if name in IGNORED_CARDS:
                ignored[name] = len(cards)
            elif self._skipped(name):
                skipped[name] = len(cards)
            else:
                self.p.add(cards[0], f"card {name} ({len(cards)} in the deck) is not supported and may change "
                                     f"the stiffness, mass or constraints; pass skip=[{name!r}] "
                                     f"(CLI: --skip {name}) to drop it")
        if by_name.get("RBE2") and self._skipped("RBE2"):
            skipped["RBE2"] = len(by_name.pop("RBE2"))
        model = Model(self.path.stem)
        self._params(by_name.get("PARAM", []), model)
        coords = self._coords(by_name)
        nodes = self._grids(by_name, coords, model)
        mats = self._materials(by_name.get("MAT1", []))
        props = self._properties(by_name, mats)
        self._elements(by_name, nodes, coords, props, mats, model)
        self._constraints(by_name, nodes, deck.case_spc, model)
        self.p.raise_if_any()
        self._finish(model, mats, props)
        if ignored:
            warnings.warn(f"{self.path.name}: ignored cards without effect on a modal model: "
                          + ", ".join(f"{k} x{v}" for k, v in sorted(ignored.items())), IgnoredInputWarning,
                          stacklevel=3)
        if skipped:
            warnings.warn(f"{self.path.name}: SKIPPED cards that change the physics (as asked): "
                          + ", ".join(f"{k} x{v}" for k, v in sorted(skipped.items())), IgnoredInputWarning,
                          stacklevel=3)
        model.meta.update({"source": str(self.path), "format": "nastran", "units": self.units,
                           "cards": dict(Counter(c.name for c in deck.cards)),
                           "ignored_cards": dict(ignored), "skipped_cards": dict(skipped)})
        return model

    # ------------------------------------------------------------------------------------------
    def _params(self, cards: list[Card], model: Model) -> None:
        self.wtmass = 1.0
        self.coupmass = None
        others = []
        for c in cards:
            name = self.f.string(c, 0, "N")
            if name == "WTMASS":
                self.wtmass = self.f.real(c, 1, "WTMASS")
                if not self.wtmass > 0:
                    self.p.add(c, f"WTMASS = {self.wtmass} must be positive")
            elif name == "COUPMASS":
                self.coupmass = self.f.int(c, 1, "COUPMASS", -1)
            else:
                others.append(name)
        model.meta["nastran_params_ignored"] = sorted(set(others))
        model.meta["nastran_coupmass"] = self.coupmass if self.coupmass is not None else -1

    def _unique(self, cards: list[Card], what: str) -> dict[int, Card]:
        out: dict[int, Card] = {}
        for c in cards:
            i = self.f.int(c, 0, f"{what} ID")
            if i in out:
                self.p.add(c, f"duplicate {what} ID {i} (first defined at {out[i].path}:{out[i].line})")
            else:
                out[i] = c
        return out

    def _coords(self, by_name) -> dict[int, _Coord]:
        raw = {}
        seen: dict[int, Card] = {}
        for kind in "RCS":
            for c in by_name.get(f"CORD2{kind}", []):
                cid = self.f.int(c, 0, "CID")
                if cid in seen or cid == 0:
                    self.p.add(c, f"duplicate coordinate system ID {cid}")
                    continue
                seen[cid] = c
                rid = self.f.int(c, 1, "RID", 0)
                abc = np.array([self.f.real(c, i, name, 0.0) for i, name in
                                zip(range(2, 11), ("A1", "A2", "A3", "B1", "B2", "B3", "C1", "C2", "C3"))])
                raw[cid] = (c, kind, rid, abc.reshape(3, 3))
        return _resolve_coords(raw, self.p)

    def _grids(self, by_name, coords, model: Model) -> dict[int, tuple[np.ndarray, int, Card]]:
        cp0 = cd0 = 0
        ps0 = ""
        for c in by_name.get("GRDSET", [])[:1]:
            cp0 = self.f.int(c, 1, "CP", 0)
            cd0 = self.f.int(c, 5, "CD", 0)
            ps0 = self.f.string(c, 6, "PS")
        grids = self._unique(by_name.get("GRID", []), "GRID")
        ids = np.array(sorted(grids), dtype=np.int64)
        xyz = np.zeros((len(ids), 3))
        self.cd = np.zeros(len(ids), dtype=np.int64)
        cps = np.zeros(len(ids), dtype=np.int64)
        self.ps: list[tuple[int, str, Card]] = []
        for k, gid in enumerate(ids):
            c = grids[gid]
            cps[k] = self.f.int(c, 1, "CP", cp0)
            xyz[k] = [self.f.real(c, 2 + d, f"X{d + 1}", 0.0) for d in range(3)]
            self.cd[k] = self.f.int(c, 5, "CD", cd0)
            ps = self.f.string(c, 6, "PS", ps0)
            if ps:
                self.ps.append((int(gid), ps, c))
            for what, cid in (("CP", cps[k]), ("CD", self.cd[k])):
                if cid not in coords and cid != -1:
                    self.p.add(c, f"{what} = {cid}: coordinate system {cid} is not defined")
        for cp in np.unique(cps):
            sel = cps == cp
            if cp in coords and cp != 0:
                xyz[sel] = coords[cp].to_basic(xyz[sel])
        self.node_ids = ids
        self.node_xyz = xyz
        self.frames = np.broadcast_to(np.eye(3), (len(ids), 3, 3)).copy()
        for cd in np.unique(self.cd):
            if cd != 0 and cd in coords:
                sel = self.cd == cd
                self.frames[sel] = coords[cd].frames(xyz[sel])
        model.add_nodes(ids, xyz)
        return {int(g): k for k, g in enumerate(ids)}

    # ------------------------------------------------------------------------------------------
    def _materials(self, cards: list[Card]) -> dict[int, tuple[float, float, float, Card]]:
        out = {}
        for mid, c in self._unique(cards, "MAT1").items():
            E = self.f.real(c, 1, "E", None)
            G = self.f.real(c, 2, "G", None)
            nu = self.f.real(c, 3, "NU", None)
            rho = self.f.real(c, 4, "RHO", 0.0)
            if E is None and G is not None and nu is not None:
                E = 2 * G * (1 + nu)
            elif nu is None and E is not None and G is not None and G > 0:
                nu = E / (2 * G) - 1
            elif E is None:
                self.p.add(c, "E is required (or G and NU)")
                E = 1.0
            if nu is None:
                nu = 0.0
            if G is not None and E and not np.isclose(G, E / (2 * (1 + nu)), rtol=1e-2):
                warnings.warn(f"{c.where()}: G = {G:g} differs from E/(2(1+nu)) = {E / (2 * (1 + nu)):g}; "
                              "shipfe uses the isotropic G from E and NU", ShipfeWarning, stacklevel=4)
            if not -1 < nu < 0.5:
                self.p.add(c, f"NU = {nu:g} is outside (-1, 0.5)")
                nu = 0.0
            if E <= 0:
                self.p.add(c, f"E = {E:g} must be positive")
            out[mid] = (E, nu, rho, c)
        return out

    def _properties(self, by_name, mats) -> dict[int, tuple[str, dict, Card]]:
        cards = [c for name in _PROPERTY_CARDS for c in by_name.get(name, [])]
        out = {}
        self.bad_props: set[int] = set()
        for pid, c in self._unique(cards, "property").items():
            try:
                data = getattr(self, f"_prop_{c.name.lower()}")(c)
            except ValueError as err:
                self.p.add(c, str(err))
                self.bad_props.add(pid)
                continue
            if data is None:
                continue
            mid = data.get("mid")
            if mid is not None and mid not in mats:
                self.p.add(c, f"material MID {mid} is not defined (no MAT1 {mid})")
                self.bad_props.add(pid)
                continue
            out[pid] = (c.name, data, c)
        return out

    def _prop_pshell(self, c: Card):
        f = self.f
        mid1 = f.int(c, 1, "MID1", None)
        t = f.real(c, 2, "T", None)
        mid2 = f.int(c, 3, "MID2", None)
        ratio = f.real(c, 4, "12I/T**3", 1.0)
        mid3 = f.int(c, 5, "MID3", None)
        nsm = f.real(c, 7, "NSM", 0.0)
        mid4 = f.int(c, 10, "MID4", None)
        problems = []
        if mid1 is None or t is None or not t > 0:
            problems.append("MID1 and a positive T are required")
        if mid2 is None or mid2 != mid1:
            problems.append(f"MID2 = {mid2} must equal MID1 = {mid1} (membrane-only or "
                            "composite-like shells are not supported)")
        if not np.isclose(ratio, 1.0):
            problems.append(f"12I/T**3 = {ratio:g} must be 1.0")
        if mid3 is not None and mid3 != mid1:
            problems.append(f"MID3 = {mid3} must be blank or MID1")
        if mid4 is not None:
            problems.append("MID4 (membrane-bending coupling) is not supported")
        if problems:
            raise ValueError("; ".join(problems))
        return {"mid": mid1, "t": t, "nsm": nsm}

    def _prop_pbar(self, c: Card):
        f = self.f
        d = {"mid": f.int(c, 1, "MID"), "A": f.real(c, 2, "A"), "I1": f.real(c, 3, "I1", 0.0),
             "I2": f.real(c, 4, "I2", 0.0), "J": f.real(c, 5, "J", 0.0), "nsm": f.real(c, 6, "NSM", 0.0)}
        k1, k2, i12 = f.real(c, 16, "K1", None), f.real(c, 17, "K2", None), f.real(c, 18, "I12", 0.0)
        if i12 != 0.0:
            raise ValueError(f"I12 = {i12:g}: unsymmetric sections are not supported")
        # PBAR: blank or 0.0 shear factors mean infinite shear stiffness
        d["k1"] = k1 if k1 else None
        d["k2"] = k2 if k2 else None
        return d

    def _library(self, c: Card, dims_from: int, beam: bool):
        f = self.f
        shape = f.string(c, 3, "TYPE")
        if shape not in SHAPE_DIMS:
            raise ValueError(f"TYPE {shape!r} is not supported; supported shapes: {', '.join(SHAPE_DIMS)}")
        n = SHAPE_DIMS[shape]
        dims = [f.real(c, dims_from + k, f"DIM{k + 1}") for k in range(n)]
        nsm = f.real(c, dims_from + n, "NSM", 0.0)
        if beam:  # PBEAML: further stations SO, X/XB, DIMs, NSM must repeat end A
            i = dims_from + n + 1
            while i < len(c.fields) and c.raw(i).strip():
                vals = [f.real(c, i + 2 + k, f"DIM{k + 1}", dims[k]) for k in range(n)]
                if not np.allclose(vals, dims):
                    raise ValueError("tapered PBEAML (stations with other dimensions) is not supported")
                i += n + 3
        A, I1, I2, J, k1, k2 = library_section(shape, dims)
        return {"mid": f.int(c, 1, "MID"), "A": A, "I1": I1, "I2": I2, "J": J, "nsm": nsm,
                "k1": k1, "k2": k2, "shape": shape, "dims": dims}

    def _prop_pbarl(self, c: Card):
        return self._library(c, 8, beam=False)

    def _prop_pbeaml(self, c: Card):
        return self._library(c, 8, beam=True)

    def _prop_pbeam(self, c: Card):
        f = self.f
        d = {"mid": f.int(c, 1, "MID"), "A": f.real(c, 2, "A"), "I1": f.real(c, 3, "I1", 0.0),
             "I2": f.real(c, 4, "I2", 0.0), "J": f.real(c, 6, "J", 0.0), "nsm": f.real(c, 7, "NSM", 0.0)}
        if f.real(c, 5, "I12", 0.0) != 0.0:
            raise ValueError("I12 != 0: unsymmetric sections are not supported")
        nlines = (len(c.fields) + 7) // 8
        lines = [c.fields[8 * k:8 * k + 8] for k in range(1, nlines)]
        so_rows = [k for k, ln in enumerate(lines) if ln and ln[0].strip().upper() in ("YES", "YESA", "NO")]
        for k in so_rows:
            ln = lines[k]
            vals = [f.real(Card(c.name, ln, c.path, c.line), j, nm, d.get(key, 0.0))
                    for j, nm, key in ((2, "A", "A"), (3, "I1", "I1"), (4, "I2", "I2"), (6, "J", "J"))]
            if not np.allclose(vals, [d["A"], d["I1"], d["I2"], d["J"]]):
                raise ValueError("tapered PBEAM (stations with other properties) is not supported")
        if so_rows:
            last = so_rows[-1] + (2 if lines[so_rows[-1]][0].strip().upper() == "YES" else 1)
        else:
            last = 1 if len(lines) >= 1 else 0      # the stress-recovery line of end A
        tail = lines[last:]
        k1 = k2 = 1.0                                # PBEAM default shear factors
        if tail:
            t = Card(c.name, tail[0], c.path, c.line)
            k1, k2 = f.real(t, 0, "K1", 1.0), f.real(t, 1, "K2", 1.0)
            others = [f.real(t, j, nm, 0.0) for j, nm in ((4, "NSI(A)"), (5, "NSI(B)"), (6, "CW(A)"), (7, "CW(B)"))]
            if any(others):
                raise ValueError("NSI / CW (non-structural inertia, warping) must be zero")
        if len(tail) > 1:
            t = Card(c.name, tail[1], c.path, c.line)
            if any(f.real(t, j, "offset", 0.0) for j in range(8)):
                raise ValueError("neutral-axis / mass-centre offsets (M1..N2B) must be zero")
        d["k1"] = k1 if k1 else None
        d["k2"] = k2 if k2 else None
        return d

    def _prop_prod(self, c: Card):
        f = self.f
        return {"mid": f.int(c, 1, "MID"), "A": f.real(c, 2, "A"), "J": f.real(c, 3, "J", 0.0),
                "nsm": f.real(c, 5, "NSM", 0.0)}

    def _prop_pelas(self, c: Card):
        if c.raw(4).strip():
            raise ValueError("PELAS with a second property on the same card is not supported; write one per card")
        return {"k": self.f.real(c, 1, "K")}

    # ------------------------------------------------------------------------------------------
    def _node(self, nodes, c: Card, gid: int, what: str) -> int | None:
        row = nodes.get(gid)
        if row is None:
            self.p.add(c, f"{what}: GRID {gid} is not defined")
        return row

    def _global_dof(self, row: int, comp: int, c: Card, what: str) -> int | None:
        """Component 1..6 in the node's CD frame -> global DOF 0..5 (only axis-aligned frames)."""
        if not 1 <= comp <= 6:
            self.p.add(c, f"{what}: component {comp} is not 1..6")
            return None
        T = self.frames[row]
        axis = T[:, (comp - 1) % 3]
        j = int(np.argmax(np.abs(axis)))
        if abs(abs(axis[j]) - 1.0) > 1e-9:
            self.p.add(c, f"{what}: component {comp} of GRID {self.node_ids[row]} is in its displacement system "
                          f"CD = {self.cd[row]}, which is not parallel to the basic axes; shipfe constrains and "
                          "connects only basic directions (constrain all of 123 or 456 instead)")
            return None
        return j + (3 if comp > 3 else 0)

    def _components(self, text: str, c: Card, what: str) -> list[int]:
        if not text or not text.isdigit() or any(ch not in "0123456" for ch in text):
            self.p.add(c, f"{what}: components {text!r} are not a string of digits 1..6")
            return []
        return sorted({int(ch) for ch in text if ch != "0"})

    def _elements(self, by_name, nodes, coords, props, mats, model: Model) -> None:
        f = self.f
        all_el = [c for name in _ELEMENT_CARDS for c in by_name.get(name, [])]
        self._unique(all_el, "element")
        self.blocks: dict[tuple[str, int], list] = defaultdict(list)   # (kind, pid) -> [(eid, conn, v)]
        self.springs: list[tuple[int, int, np.ndarray, str]] = []
        self.masses: list[tuple[int, float, np.ndarray, np.ndarray]] = []
        self.rods: list[tuple[int, int, int, int | None, dict]] = []   # eid, n1, n2, pid | None, data

        def prop(c: Card, pid: int, allowed: tuple[str, ...]):
            p = props.get(pid)
            if p is None:
                if pid not in self.bad_props:
                    self.p.add(c, f"property PID {pid} is not defined")
                return None
            if p[0] not in allowed:
                self.p.add(c, f"property PID {pid} is a {p[0]}; {c.name} needs {' or '.join(allowed)}")
                return None
            return p

        for name, nn in _SHELL_CARDS.items():
            for c in by_name.get(name, []):
                eid = f.int(c, 0, "EID")
                pid = f.int(c, 1, "PID", eid)
                g = [f.int(c, 2 + k, f"G{k + 1}") for k in range(nn)]
                zoffs = f.real(c, 7 if nn == 4 else 6, "ZOFFS", 0.0)
                ts = [f.real(c, (10 if nn == 4 else 9) + k, f"T{k + 1}", None) for k in range(nn)]
                p = prop(c, pid, ("PSHELL",))
                rows = [self._node(nodes, c, gi, f"G{k + 1}") for k, gi in enumerate(g)]
                if zoffs:
                    self.p.add(c, f"ZOFFS = {zoffs:g}: shell offsets are not supported")
                if p is not None and any(t is not None and not np.isclose(t, p[1]["t"]) for t in ts):
                    self.p.add(c, "corner thicknesses T1..T4 that differ from PSHELL T are not supported")
                if p is not None and None not in rows:
                    self.blocks[("shell4" if nn == 4 else "shell3", pid)].append((eid, g, None))

        bar_defaults = {}
        for name, dname in (("CBAR", "BAROR"), ("CBEAM", "BEAMOR")):
            dc = by_name.get(dname, [])
            bar_defaults[name] = dc[0] if dc else None
        for name in ("CBAR", "CBEAM"):
            dflt = bar_defaults[name]
            for c in by_name.get(name, []):
                eid = f.int(c, 0, "EID")
                pid = f.int(c, 1, "PID", f.int(dflt, 1, "PID", eid) if dflt else eid)
                ga, gb = f.int(c, 2, "GA"), f.int(c, 3, "GB")
                x1 = c.raw(4).strip() or (dflt.raw(4).strip() if dflt else "")
                src = c if c.raw(4).strip() else dflt
                offt = f.string(c, 7, "OFFT", f.string(dflt, 7, "OFFT", "GGG") if dflt else "GGG")
                p = prop(c, pid, ("PBAR", "PBARL") if name == "CBAR" else ("PBEAM", "PBEAML"))
                ra, rb = self._node(nodes, c, ga, "GA"), self._node(nodes, c, gb, "GB")
                pins = [c.raw(8).strip(), c.raw(9).strip()]
                if any(pn and pn != "0" for pn in pins):
                    self.p.add(c, f"pin flags PA/PB = {pins[0] or '-'}/{pins[1] or '-'} are not supported")
                if any(f.real(c, 10 + k, "W", 0.0) for k in range(6)):
                    self.p.add(c, "offsets W1A..W3B must be zero (beam offsets are not supported)")
                if name == "CBEAM" and (f.int(c, 16, "SA", 0) or f.int(c, 17, "SB", 0)):
                    self.p.add(c, "warping scalar points SA/SB are not supported")
                v = None
                if not x1:
                    self.p.add(c, "orientation (X1, X2, X3 or G0) is required")
                elif _INT.match(x1):
                    r0 = self._node(nodes, c, int(x1), "G0")
                    if r0 is not None and ra is not None:
                        v = self.node_xyz[r0] - self.node_xyz[ra]
                else:
                    v = np.array([f.real(src, 4 + k, f"X{k + 1}", 0.0) for k in range(3)])
                    if ra is not None and offt[:1] != "B":
                        v = self.frames[ra] @ v
                if p is not None and ra is not None and rb is not None and v is not None:
                    self.blocks[("beam2", pid)].append((eid, [ga, gb], v))

        for c in by_name.get("CROD", []):
            eid = f.int(c, 0, "EID")
            pid = f.int(c, 1, "PID", eid)
            g1, g2 = f.int(c, 2, "G1"), f.int(c, 3, "G2")
            p = prop(c, pid, ("PROD",))
            if p is not None and None not in (self._node(nodes, c, g1, "G1"), self._node(nodes, c, g2, "G2")):
                self.rods.append((eid, g1, g2, pid, p[1], c))
        for c in by_name.get("CONROD", []):
            eid = f.int(c, 0, "EID")
            g1, g2 = f.int(c, 1, "G1"), f.int(c, 2, "G2")
            d = {"mid": f.int(c, 3, "MID"), "A": f.real(c, 4, "A"), "J": f.real(c, 5, "J", 0.0),
                 "nsm": f.real(c, 7, "NSM", 0.0)}
            if d["mid"] not in mats:
                self.p.add(c, f"material MID {d['mid']} is not defined (no MAT1 {d['mid']})")
            elif None not in (self._node(nodes, c, g1, "G1"), self._node(nodes, c, g2, "G2")):
                self.rods.append((eid, g1, g2, None, d, c))

        self.dir_masses: list[tuple[int, int, float]] = []
        for c in by_name.get("CMASS2", []):
            m, g1, c1 = f.real(c, 1, "M"), f.int(c, 2, "G1", 0), f.int(c, 3, "C1", 0)
            if f.int(c, 4, "G2", 0):
                self.p.add(c, "CMASS2 between two grid points is not supported (only grounded masses)")
                continue
            row = self._node(nodes, c, g1, "G1")
            dof = self._global_dof(row, c1, c, "G1") if row is not None else None
            if dof is None:
                continue
            if dof > 2 or m is None or m < 0:
                self.p.add(c, f"CMASS2 needs a translational component (1-3) and M >= 0; got C1 = {c1}, M = {m}")
                continue
            self.dir_masses.append((g1, dof, m))

        for name in ("CELAS1", "CELAS2"):
            for c in by_name.get(name, []):
                eid = f.int(c, 0, "EID")
                if name == "CELAS1":
                    pid = f.int(c, 1, "PID", eid)
                    p = prop(c, pid, ("PELAS",))
                    k = p[1]["k"] if p else None
                else:
                    k = f.real(c, 1, "K")      # GE (field 8): damping, no effect on K and M
                g1, c1 = f.int(c, 2, "G1", 0), f.int(c, 3, "C1", 0)
                g2, c2 = f.int(c, 4, "G2", 0), f.int(c, 5, "C2", 0)
                if k is None:
                    continue
                ends = []
                for gi, ci, label in ((g1, c1, "G1"), (g2, c2, "G2")):
                    if gi == 0:
                        continue
                    row = self._node(nodes, c, gi, label)
                    dof = self._global_dof(row, ci, c, label) if row is not None else None
                    ends.append((gi, dof))
                if not ends or any(dof is None for _, dof in ends):
                    if not ends:
                        self.p.add(c, "at least one grid point is required (scalar points are not supported)")
                    continue
                if len(ends) == 2 and ends[0][1] != ends[1][1]:
                    self.p.add(c, "a spring between different components of its two grid points is not supported")
                    continue
                kk = np.zeros(6)
                Lm, F = UNIT_SYSTEMS[self.units]
                kk[ends[0][1]] = k * (F / Lm if ends[0][1] < 3 else F * Lm)   # SI: N/m or N m/rad
                if k < 0:
                    self.p.add(c, f"negative stiffness K = {k:g} is not supported")
                    continue
                self.springs.append((ends[0][0], ends[1][0] if len(ends) == 2 else GROUND, kk, f"{name} {eid}"))

        for c in by_name.get("CONM2", []):
            eid = f.int(c, 0, "EID")
            g = f.int(c, 1, "G")
            cid = f.int(c, 2, "CID", 0)
            m = f.real(c, 3, "M", 0.0)
            x = np.array([f.real(c, 4 + k, f"X{k + 1}", 0.0) for k in range(3)])
            i11, i21, i22, i31, i32, i33 = (f.real(c, 8 + k, nm, 0.0)
                                            for k, nm in enumerate(("I11", "I21", "I22", "I31", "I32", "I33")))
            # NASTRAN CONM2 inertia matrix: [[I11, -I21, -I31], [-I21, I22, -I32], [-I31, -I32, I33]]
            J = np.array([[i11, -i21, -i31], [-i21, i22, -i32], [-i31, -i32, i33]])
            row = self._node(nodes, c, g, "G")
            if row is None:
                continue
            if cid == -1:
                offset = x - self.node_xyz[row]
            elif cid in coords:
                T = coords[cid].frames(self.node_xyz[row][None])[0] if cid else np.eye(3)
                offset = T @ x
                J = T @ J @ T.T
            else:
                self.p.add(c, f"CID = {cid}: coordinate system {cid} is not defined")
                continue
            if m < 0:
                self.p.add(c, f"mass M = {m:g} must not be negative")
                continue
            self.masses.append((g, m, J, offset))

    def _constraints(self, by_name, nodes, case_spc: list[int], model: Model) -> None:
        f = self.f
        sets: dict[int, list[tuple[int, str, Card]]] = defaultdict(list)
        for c in by_name.get("SPC", []):
            sid = f.int(c, 0, "SID")
            for j in (1, 4):
                if c.raw(j).strip():
                    g = f.int(c, j, "G")
                    comps = f.string(c, j + 1, "C")
                    if f.real(c, j + 2, "D", 0.0) != 0.0:
                        self.p.add(c, "enforced displacement D != 0 is not supported")
                    sets[sid].append((g, comps, c))
        for c in by_name.get("SPC1", []):
            sid = f.int(c, 0, "SID")
            comps = f.string(c, 1, "C")
            for g in _thru_list(f, c, 2, "G"):
                sets[sid].append((g, comps, c))
        adds = {f.int(c, 0, "SID"): (_thru_list(f, c, 1, "S"), c) for c in by_name.get("SPCADD", [])}
        chosen = self.spc_set
        available = sorted(set(sets) | set(adds))
        if chosen is None:
            distinct = sorted(set(case_spc))
            if len(distinct) == 1:
                chosen = distinct[0]
            elif len(distinct) > 1:
                self.p.add(None, f"case control selects several SPC sets {distinct}; pass spc_set= to choose one")
            elif len(available) == 1:
                chosen = available[0]
            elif len(available) > 1:
                self.p.add(None, f"the deck has SPC sets {available} and case control selects none; "
                                 "pass spc_set= to choose one")
        rows: list[tuple[int, str, Card]] = list(self.ps)
        if chosen is not None:
            if chosen in adds:
                for s in adds[chosen][0]:
                    if s not in sets:
                        self.p.add(adds[chosen][1], f"SPC set {s} is not defined")
                    rows += sets.get(s, [])
            elif chosen in sets:
                rows += sets[chosen]
            else:
                self.p.add(None, f"SPC set {chosen} (selected) is not defined; the deck has {available or 'none'}")
        fixed = []
        for g, comps, c in rows:
            row = self._node(nodes, c, g, "constraint")
            if row is None:
                continue
            cs = self._components(comps, c, f"GRID {g}")
            trans, rot = [k for k in cs if k <= 3], [k for k in cs if k > 3]
            for group, full in ((trans, (1, 2, 3)), (rot, (4, 5, 6))):
                if len(group) == 3:          # all three directions: the same in any frame
                    fixed += [(g, k - 1) for k in full]
                else:
                    for k in group:
                        dof = self._global_dof(row, k, c, f"constraint on GRID {g}")
                        if dof is not None:
                            fixed.append((g, dof))
        model.meta["spc_set"] = chosen
        self.fixed = fixed
        self._rigid_links(by_name.get("RBE2", []), nodes, model)

    def _rigid_links(self, cards: list[Card], nodes, model: Model) -> None:
        """RBE2 EID GN CM GM1 GM2 ... [ALPHA]: the CM components of each GMi follow GN rigidly.
        A CM subset of translations (or rotations) must be all three, or the slave's CD frame
        must be aligned with the basic axes, as for constraints."""
        f = self.f
        for c in cards:
            gn = f.int(c, 1, "GN")
            cm = f.string(c, 2, "CM")
            if self._node(nodes, c, gn, "RBE2 independent node") is None:
                continue
            slaves: list[int] = []
            i = 3
            while i < len(c.fields):
                raw = c.raw(i).strip().upper()
                if not raw:
                    i += 1
                    continue
                if "." in raw:
                    break              # ALPHA, the thermal expansion (NASTRAN reals carry a point): no effect here
                if raw == "THRU":
                    b = f.int(c, i + 1, "GM")
                    slaves += list(range(slaves[-1] + 1, b + 1)) if slaves else []
                    i += 2
                    continue
                slaves.append(f.int(c, i, "GM"))
                i += 1
            if not slaves:
                self.p.add(c, "RBE2 has no dependent grid points")
                continue
            comps = self._components(cm, c, f"RBE2 {f.int(c, 0, 'EID')}")
            for g in slaves:
                row = self._node(nodes, c, g, "RBE2 dependent node")
                if row is None:
                    continue
                dofs = []
                trans, rot = [k for k in comps if k <= 3], [k for k in comps if k > 3]
                for group, full in ((trans, (1, 2, 3)), (rot, (4, 5, 6))):
                    if len(group) == 3:
                        dofs += [k - 1 for k in full]
                    else:
                        for k in group:
                            d = self._global_dof(row, k, c, f"RBE2 dependent GRID {g}")
                            if d is not None:
                                dofs.append(d)
                if dofs:
                    model.add_rigid_links(gn, [g], dofs, label=f"RBE2 {f.int(c, 0, 'EID')}")

    # ------------------------------------------------------------------------------------------
    def _finish(self, model: Model, mats, props) -> None:
        """Build materials, sections, blocks, springs and masses in SI units."""
        Lm, F = UNIT_SYSTEMS[self.units]
        M = F / Lm                       # kg per mass unit (force s^2 / length)
        w = self.wtmass
        model.xyz = model.xyz * Lm
        stress, dens = F / Lm**2, M / Lm**3 * w
        used_mats = set()
        for pid, (name, d, _) in props.items():
            if "mid" in d:
                used_mats.add(d["mid"])
        for _, _, _, _, d, _ in self.rods:
            used_mats.add(d["mid"])
        for mid in sorted(used_mats):
            E, nu, rho, _ = mats[mid]
            model.add_material(Material(f"MAT1_{mid}", E * stress, nu, rho * dens))

        for pid, (name, d, _) in props.items():
            sec = f"{name}_{pid}"
            mat = f"MAT1_{d['mid']}" if "mid" in d else None
            if name == "PSHELL":
                model.add_section(ShellSection(sec, mat, d["t"] * Lm, d["nsm"] * M / Lm**2 * w))
            elif name in ("PBAR", "PBARL", "PBEAM", "PBEAML"):
                model.add_section(BeamSection(sec, mat, A=d["A"] * Lm**2, Iy=d["I2"] * Lm**4, Iz=d["I1"] * Lm**4,
                                              J=d["J"] * Lm**4, ky=d["k1"], kz=d["k2"], nsm=d["nsm"] * M / Lm * w))
        for (kind, pid), items in sorted(self.blocks.items()):
            name = props[pid][0]
            ids = [e for e, _, _ in items]
            conn = [g for _, g, _ in items]
            ori = np.array([v for _, _, v in items]) if kind == "beam2" else None
            model.add_elements(kind, f"{name}_{pid}", ids, conn, ori)
            model.element_sets[f"{name}_{pid}"] = np.asarray(ids, dtype=np.int64)
        # rods: one bar section per (property, material, area); torsion as rotational springs
        rod_secs: dict[tuple, list] = defaultdict(list)
        for eid, g1, g2, pid, d, c in self.rods:
            key = (f"PROD_{pid}" if pid is not None else f"CONROD_{d['mid']}_{d['A']:.9g}_{d['nsm']:.9g}")
            rod_secs[(key, d["mid"], d["A"], d["nsm"])].append((eid, g1, g2, d, c))
            if d["J"]:
                r1, r2 = model.node_rows([g1, g2])
                ax = model.xyz[r2] - model.xyz[r1]
                L = np.linalg.norm(ax)
                j = int(np.argmax(np.abs(ax)))
                if L == 0 or abs(abs(ax[j]) / L - 1) > 1e-9:
                    self.p.add(c, f"torsion J = {d['J']:g} of a rod that is not along a basic axis is not "
                                  "supported (set J blank or use CBAR)")
                    continue
                E, nu, _, _ = mats[d["mid"]]
                kk = np.zeros(6)
                kk[3 + j] = E * stress / (2 * (1 + nu)) * d["J"] * Lm**4 / L
                self.springs.append((g1, g2, kk, f"{c.name} {eid} torsion (G J / L)"))
        for (key, mid, A, nsm), items in rod_secs.items():
            model.add_section(BarSection(key, f"MAT1_{mid}", A * Lm**2, nsm * M / Lm * w))
            model.add_elements("bar2", key, [e for e, *_ in items], [[g1, g2] for _, g1, g2, *_ in items])
            model.element_sets[key] = np.asarray([e for e, *_ in items], dtype=np.int64)
        self.p.raise_if_any()
        for g1, g2, kk, label in self.springs:
            model.add_springs([g1], [g2], kk[None], label=label)
        for g, m, J, off in self.masses:
            model.add_point_masses([g], m * M * w, J[None] * M * Lm**2 * w, off[None] * Lm, label="CONM2")
        for g, dof, m in getattr(self, "dir_masses", []):
            mm = np.zeros(3)
            mm[dof] = m * M * w
            model.add_directional_masses([g], mm[None], label="CMASS2")
        if self.fixed:
            fx = np.array(self.fixed, dtype=np.int64)
            for d in range(6):
                sel = fx[:, 1] == d
                if np.any(sel):
                    model.fix(np.unique(fx[sel, 0]), [d])
        if w != 1.0:
            warnings.warn(f"{self.path.name}: PARAM WTMASS = {w:g}: every mass (MAT1 RHO, NSM, CONM2 mass and "
                          f"inertia) was multiplied by {w:g}", MassScaledWarning, stacklevel=4)
        model.meta["wtmass"] = w
        model.meta["mass_note"] = (f"masses multiplied by PARAM WTMASS = {w:g}" if w != 1.0 else "no WTMASS scaling")


def read_bdf(path: Union[str, os.PathLike], units: str = "si", skip: Iterable[str] | bool = (),
             spc_set: int | None = None) -> Model:
    """Read a NASTRAN bulk data deck.

    ``units``: the deck's consistent unit system (a key of ``UNIT_SYSTEMS``), converted to SI.
    ``skip``: card names to drop although they change the physics (or ``True`` for all).
    ``spc_set``: the SPC set to apply; by default the one case control names, else the only one.
    Raises InputFormatError listing every problem with its file and line.
    """
    path = Path(path)
    if not path.exists():
        raise InputFormatError("file not found", path=str(path))
    skip_set: set[str] | bool = skip if skip is True else {s.upper() for s in skip}
    return _BdfReader(path, units, skip_set, spc_set).read()


__all__ = ["read_bdf", "UNIT_SYSTEMS", "IGNORED_CARDS", "SHAPE_DIMS", "library_section", "MassScaledWarning",
           "Card"]


from .registry import register_reader  # noqa: E402  (registration needs read_bdf defined)

register_reader("nastran", [".bdf", ".dat", ".nas"], read_bdf)
