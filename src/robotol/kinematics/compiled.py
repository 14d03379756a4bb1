"""The DH chain loop compiled with numba, when numba is installed (``pip install 'robotol[fast]'``).

The numpy chain (:func:`robotol.kinematics.forward._chain_end`) passes over every array once per operation; the
compiled loop keeps a sample's frame in registers through all the links. It does the same floating-point
operations in the same order, with no contraction into fused multiply-adds and no reassociation (numba's
default), so its poses are the numpy chain's bit for bit (a test checks it on random robots of both DH
conventions). The cosines and sines come from the same numpy code either way; only the chain is compiled.

Which path runs is a matter of speed only. ``ROBOTOL_COMPILED`` chooses: ``0`` never compiles, ``1`` compiles
before the first chain, unset (the default) compiles once a process has evaluated :data:`COMPILE_AFTER` chains
with numpy, or at once for a study planned at that many evaluations (``run_study`` calls
:func:`load_compiled_chain`), so that small studies (the paper's) never pay for importing numba and loading the
kernel (about half a second; the first time on a machine, compiling it takes a few seconds and is cached on disk).

Public names: ``COMPILE_AFTER``, ``compiled_chain(evaluations)``, ``load_compiled_chain()``.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

from robotol.errors import KinematicsError

COMPILE_AFTER = 5_000_000
"""Chain evaluations a process runs with numpy before it loads the compiled chain (by default): about 1.5 s of
numpy work on the development machine, three times the cost of loading the kernel."""

_SETTING = "ROBOTOL_COMPILED"
_STATE: dict[str, Any] = {"evaluated": 0, "kernel": None, "failed": False}


def _setting() -> str:
    value = os.environ.get(_SETTING, "").strip()
    if value not in ("", "0", "1"):
        raise KinematicsError(f"{_SETTING} must be 0 (numpy only), 1 (compiled) or unset (automatic); got {value!r}")
    return value


def compiled_chain(evaluations: int) -> Callable[..., None] | None:
    """The compiled chain for a call about to evaluate ``evaluations`` chains, or None: evaluate them with numpy.

    None when numba is not installed, when ``ROBOTOL_COMPILED=0``, or (unset) while this process has evaluated
    fewer than :data:`COMPILE_AFTER` chains.
    """
    setting = _setting()
    if setting == "0" or _STATE["failed"]:
        return None
    if _STATE["kernel"] is None:
        if setting == "" and _STATE["evaluated"] < COMPILE_AFTER:
            _STATE["evaluated"] += evaluations
            return None
        load_compiled_chain()
    return _STATE["kernel"]


def load_compiled_chain() -> bool:
    """Load the compiled chain now, unless ``ROBOTOL_COMPILED=0``; whether it is loaded (False: no numba).

    For a process about to evaluate many chains: a large study, a dask worker (``robotol.evaluate.worker``).
    """
    if _setting() == "0" or _STATE["failed"]:
        return False
    if _STATE["kernel"] is None:
        _STATE["kernel"] = _load()
        _STATE["failed"] = _STATE["kernel"] is None
    return _STATE["kernel"] is not None


def _load() -> Callable[..., None] | None:
    """The compiled chain, or None when numba is missing or cannot compile it (the numpy chain then runs)."""
    try:
        import numba
    except ImportError:
        return None
    signature = "void(boolean, float64[:, :], float64[:, :], float64[:, :], float64[:, :], float64[:, :], " + (
        "float64[:, :], float64[:, :], float64[:, :], float64[:, :], float64[:, :], float64[:, :])"
    )
    for cache in (True, False):  # no writable cache directory (a read-only install, no home): compile each time
        try:
            return numba.njit(signature, cache=cache, nogil=True)(_chain)
        except Exception:  # a broken numba install must not stop a study that numpy can run
            continue
    return None


def _chain(standard, base, cos_theta, sin_theta, cos_alpha, sin_alpha, d, a, c0, c1, c2, p):  # pragma: no cover
    """The tool-flange frame columns ``c0, c1, c2, p`` (3, m) from a constant ``base`` (4, 4) and the link terms,
    each (n, m); the arithmetic of ``forward._chain_end``, operation for operation. (Run compiled: coverage
    cannot see inside.)"""
    links, samples = cos_theta.shape
    for sample in range(samples):
        x0, x1, x2 = base[0, 0], base[1, 0], base[2, 0]
        y0, y1, y2 = base[0, 1], base[1, 1], base[2, 1]
        z0, z1, z2 = base[0, 2], base[1, 2], base[2, 2]
        p0, p1, p2 = base[0, 3], base[1, 3], base[2, 3]
        for link in range(links):
            ct, st = cos_theta[link, sample], sin_theta[link, sample]
            ca, sa = cos_alpha[link, sample], sin_alpha[link, sample]
            dd, aa = d[link, sample], a[link, sample]
            if standard:
                # Rz(theta): x, y from the old x, y; Tz(d) Tx(a): p; Rx(alpha): y, z.
                u0, u1, u2 = x0 * ct + y0 * st, x1 * ct + y1 * st, x2 * ct + y2 * st
                v0, v1, v2 = y0 * ct - x0 * st, y1 * ct - x1 * st, y2 * ct - x2 * st
                p0, p1, p2 = p0 + z0 * dd, p1 + z1 * dd, p2 + z2 * dd
                p0, p1, p2 = p0 + u0 * aa, p1 + u1 * aa, p2 + u2 * aa
                y0, y1, y2 = v0 * ca + z0 * sa, v1 * ca + z1 * sa, v2 * ca + z2 * sa
                z0, z1, z2 = z0 * ca - v0 * sa, z1 * ca - v1 * sa, z2 * ca - v2 * sa
                x0, x1, x2 = u0, u1, u2
            else:
                # Rx(alpha): y, z from the old y, z; Tx(a): p; Rz(theta): x, y; Tz(d): p.
                v0, v1, v2 = y0 * ca + z0 * sa, y1 * ca + z1 * sa, y2 * ca + z2 * sa
                z0, z1, z2 = z0 * ca - y0 * sa, z1 * ca - y1 * sa, z2 * ca - y2 * sa
                p0, p1, p2 = p0 + x0 * aa, p1 + x1 * aa, p2 + x2 * aa
                u0, u1, u2 = x0 * ct + v0 * st, x1 * ct + v1 * st, x2 * ct + v2 * st
                y0, y1, y2 = v0 * ct - x0 * st, v1 * ct - x1 * st, v2 * ct - x2 * st
                p0, p1, p2 = p0 + z0 * dd, p1 + z1 * dd, p2 + z2 * dd
                x0, x1, x2 = u0, u1, u2
        c0[0, sample], c0[1, sample], c0[2, sample] = x0, x1, x2
        c1[0, sample], c1[1, sample], c1[2, sample] = y0, y1, y2
        c2[0, sample], c2[1, sample], c2[2, sample] = z0, z1, z2
        p[0, sample], p[1, sample], p[2, sample] = p0, p1, p2


def reset_for_tests() -> None:
    """Forget what this process has evaluated and loaded (tests of the automatic choice)."""
    _STATE.update(evaluated=0, kernel=None, failed=False)
