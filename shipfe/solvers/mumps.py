"""MUMPS (sequential, the Debian/Ubuntu ``libmumps-seq-dev`` package) as a factorization backend.

No Python binding of MUMPS installs against current numpy, so shipfe carries a 60-line C
shim (``mumps_shim.c``) over the MUMPS C interface and builds it on first use with the
system C compiler: ``cc -O2 -shared -fPIC mumps_shim.c -ldmumps_seq``.  The library goes to
``$SHIPFE_CACHE`` (default ``~/.cache/shipfe``), named by a hash of the shim source.  Where
the compiler, the header or the library is missing the backend is simply unavailable, and
``mumps_unavailable_reason()`` says why.

MUMPS factors the upper triangle as LDL^T: ``sym = 1`` for a positive definite matrix,
``sym = 2`` (1x1 and 2x2 pivots) otherwise; INFOG(12), the number of negative pivots, is
the inertia the Sturm check needs (MUMPS 5.5 user guide, sec. 6.2).
"""
from __future__ import annotations

import ctypes
import ctypes.util
import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from ..errors import SolverError
from .factorization import Factorization, Inertia, UpperTriangle, upper_triangle

_SOURCE = Path(__file__).with_name("mumps_shim.c")
_LIB: ctypes.CDLL | None = None
_REASON: str | None = None

#: MUMPS orderings (ICNTL(7)): 7 lets MUMPS choose (SCOTCH or METIS where linked, else AMD)
ORDERING_AUTO = 7


def _cache_dir() -> Path:
    return Path(os.environ.get("SHIPFE_CACHE", Path.home() / ".cache" / "shipfe"))


def _build(target: Path) -> None:
    cc = os.environ.get("CC", "cc")
    if shutil.which(cc) is None:
        raise OSError(f"no C compiler ({cc}) to build the MUMPS shim")
    target.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=target.parent) as tmp:
        out = Path(tmp) / target.name
        cmd = [cc, "-O2", "-shared", "-fPIC", str(_SOURCE), "-o", str(out), "-ldmumps_seq"]
        cp = subprocess.run(cmd, capture_output=True, text=True)
        if cp.returncode != 0:
            raise OSError(f"building the MUMPS shim failed: {cp.stderr.strip()[-300:]}")
        os.replace(out, target)          # atomic: a concurrent build never sees half a file


def _library() -> ctypes.CDLL | None:
    """The shim, built on first use; None (with the reason kept) where MUMPS is not installed."""
    global _LIB, _REASON
    if _LIB is not None or _REASON is not None:
        return _LIB
    try:
        if ctypes.util.find_library("dmumps_seq") is None:
            raise OSError("libdmumps_seq not found (install the libmumps-seq-dev package)")
        digest = hashlib.sha256(_SOURCE.read_bytes()).hexdigest()[:12]
        target = _cache_dir() / f"libshipfe_mumps_{digest}.so"
        if not target.exists():
            _build(target)
        lib = ctypes.CDLL(str(target))
        i32p = ctypes.POINTER(ctypes.c_int32)
        f64p = ctypes.POINTER(ctypes.c_double)
        lib.shipfe_mumps_factor.restype = ctypes.c_void_p
        lib.shipfe_mumps_factor.argtypes = [ctypes.c_int32, ctypes.c_longlong, i32p, i32p, f64p,
                                            ctypes.c_int32, ctypes.c_int32, i32p]
        lib.shipfe_mumps_solve.restype = ctypes.c_int32
        lib.shipfe_mumps_solve.argtypes = [ctypes.c_void_p, ctypes.c_int32, f64p]
        lib.shipfe_mumps_free.restype = None
        lib.shipfe_mumps_free.argtypes = [ctypes.c_void_p]
        _LIB = lib
    except OSError as err:
        _REASON = str(err)
    return _LIB


def mumps_available() -> bool:
    return _library() is not None


def mumps_unavailable_reason() -> str | None:
    _library()
    return _REASON


class MumpsFactorization(Factorization):
    """Sequential MUMPS LDL^T of the upper triangle of symmetric A."""

    backend = "mumps"

    def __init__(self, A: "sp.spmatrix | UpperTriangle", positive_definite: bool = False,
                 ordering: int = ORDERING_AUTO) -> None:
        lib = _library()
        if lib is None:
            raise SolverError(f"MUMPS is not available: {_REASON}")
        U = (A.U if isinstance(A, UpperTriangle) else upper_triangle(A)).tocoo()
        self.n = U.shape[0]
        # MUMPS keeps pointers to these arrays: hold them as long as the instance lives
        self._irn = np.ascontiguousarray(U.row + 1, dtype=np.int32)
        self._jcn = np.ascontiguousarray(U.col + 1, dtype=np.int32)
        self._a = np.ascontiguousarray(U.data, dtype=np.float64)
        self._info = np.zeros(5, dtype=np.int32)
        i32p = ctypes.POINTER(ctypes.c_int32)
        f64p = ctypes.POINTER(ctypes.c_double)
        self._lib = lib
        self._h = lib.shipfe_mumps_factor(self.n, len(self._a), self._irn.ctypes.data_as(i32p),
                                          self._jcn.ctypes.data_as(i32p), self._a.ctypes.data_as(f64p),
                                          1 if positive_definite else 2, ordering, self._info.ctypes.data_as(i32p))
        code = int(self._info[0])
        if code < 0:
            self.free()
            what = {-10: " (numerically singular" + (" or not positive definite)" if positive_definite else ")"),
                    -9: " (workspace too small)", -13: " (out of memory)"}.get(code, "")
            raise SolverError(f"MUMPS could not factor the {self.n}-DOF matrix: INFOG(1) = {code}, "
                              f"INFOG(2) = {int(self._info[1])}{what}")

    def solve(self, b: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        x = np.array(b, dtype=np.float64, order="F", copy=True)   # MUMPS solves in place
        nrhs = 1 if x.ndim == 1 else x.shape[1]
        code = self._lib.shipfe_mumps_solve(self._h, nrhs, x.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
        if code < 0:
            raise SolverError(f"MUMPS solve failed: INFOG(1) = {code}")
        return x

    def inertia(self) -> Inertia | None:
        neg, null = int(self._info[2]), int(self._info[3])
        return Inertia(neg, null, self.n - neg - null)

    @property
    def factor_nnz(self) -> int:
        v = int(self._info[4])
        return v if v >= 0 else -v * 1_000_000

    def free(self) -> None:
        if getattr(self, "_h", None):
            self._lib.shipfe_mumps_free(self._h)
            self._h = None
