"""The one set of input checks: vectors, per-joint values and gains, times, and config files.

Every layer above :mod:`pinarm.errors` (the arm, the references, the controllers, the simulator)
checks its inputs here, so a message for the same mistake reads the same everywhere.
"""

from __future__ import annotations

import math
import os
import stat
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from pinarm.errors import ConfigurationError, NonFiniteError, ShapeError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib


def vector(x: npt.ArrayLike, n: int, name: str) -> np.ndarray:
    """Return ``x`` as a finite float vector of shape (n,), or raise a :class:`PinarmError`.

    The fast path (an ndarray of float64 already of the right shape) costs about half a
    microsecond: one Python sum detects NaN and infinity (a finite vector whose sum overflows to
    infinity falls through to the exact check).
    """
    if type(x) is not np.ndarray or x.dtype is not _FLOAT64:
        x = _as_float_array(x, n, name)
    if x.shape != (n,):
        raise ShapeError(name, (n,), x.shape)
    if not math.isfinite(sum(x.tolist())) and not np.isfinite(x).all():
        raise NonFiniteError(name)
    return x


_FLOAT64 = np.dtype(np.float64)


def finite_result(x: np.ndarray, what: str) -> np.ndarray:
    """``x`` (a result computed from checked inputs) if it is finite, else a
    :class:`NonFiniteError`: the inputs were finite but too large for float64 arithmetic."""
    if not math.isfinite(sum(x.ravel().tolist())) and not np.isfinite(x).all():
        raise NonFiniteError(
            what, "overflowed to NaN or infinity: the inputs are finite but too large for float64"
        )
    return x


def _as_float_array(x: npt.ArrayLike, n: int, name: str) -> np.ndarray:
    if np.iscomplexobj(x):
        raise ShapeError(name, (n,), np.shape(x), "real numbers, got complex values")
    try:
        return np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise ShapeError(
            name, (n,), np.shape(np.asarray(x, dtype=object)), f"numbers, got {x!r:.80}"
        ) from err


def per_joint(value: npt.ArrayLike, n: int, name: str, *, positive: bool = False) -> np.ndarray:
    """Broadcast a scalar or a per-joint array to a non-negative vector of shape (n,).

    Args:
        value: a scalar or an array of shape (n,).
        n: the number of joints.
        name: the parameter's name, for error messages.
        positive: require every entry > 0 instead of >= 0.
    """
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise ConfigurationError(
            f"{name}: expected a number or one number per joint ({n}), got {type(value).__name__}"
        ) from err
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    arr = vector(arr, n, name).copy()
    if positive and (arr <= 0).any():
        raise ConfigurationError(f"{name}: every entry must be > 0, got {arr.tolist()}")
    if (arr < 0).any():
        raise ConfigurationError(f"{name}: every entry must be >= 0, got {arr.tolist()}")
    return arr


def joint_array(
    value: npt.ArrayLike, name: str, *, expected: str = "a 1-D array of numbers"
) -> np.ndarray:
    """``value`` as a finite float array of ndim 0 or 1 (a scalar or one entry per joint).

    Args:
        value: the input.
        name: the parameter's name, for error messages.
        expected: what the message says was expected besides a number.
    """
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise ConfigurationError(f"{name}: expected a number or {expected}") from err
    if arr.ndim > 1:
        raise ShapeError(name, (arr.shape[-1],), arr.shape)
    if not np.isfinite(arr).all():
        raise ConfigurationError(f"{name}: every entry must be a finite number, got {arr.tolist()}")
    return arr


def gain(value: npt.ArrayLike, name: str, *, positive: bool = False) -> np.ndarray:
    """A gain as a float array of ndim 0 (scalar) or 1 (per joint), checked ≥ 0 (or > 0)."""
    arr = joint_array(value, name, expected="one number per joint")
    bound = "> 0" if positive else ">= 0"
    if (arr <= 0).any() if positive else (arr < 0).any():
        raise ConfigurationError(f"{name}: every entry must be {bound}, got {arr.tolist()}")
    return arr


def shared_size(
    arrays: Mapping[str, np.ndarray], n: int | None = None, *, agree: str | None = None
) -> int | None:
    """The length shared by the 1-D arrays among ``arrays`` (scalars broadcast), or ``n`` (which
    may be ``None``) when all are scalars.

    Args:
        arrays: the parameters by name.
        n: a length the 1-D arrays must have, when known.
        agree: what the message adds when two arrays disagree (e.g. ``"per-joint gains must
            agree"``); by default the message names the array alone.

    Raises:
        ShapeError: two arrays disagree on the length, or disagree with ``n``.
    """
    size, first = n, None
    for name, arr in arrays.items():
        if arr.ndim != 1:
            continue
        if size is None:
            size, first = arr.shape[0], name
        elif arr.shape[0] != size:
            what = (
                name if agree is None or first is None else f"{name} ({agree}, {first} has {size})"
            )
            raise ShapeError(what, (size,), arr.shape)
    return size


def broadcast(arr: np.ndarray, n: int, name: str) -> np.ndarray:
    """A scalar or per-joint array broadcast to shape (n,); a per-joint array of the wrong size is
    a :class:`ShapeError`."""
    if arr.ndim == 1 and arr.shape[0] != n:
        raise ShapeError(name, (n,), arr.shape)
    return np.broadcast_to(arr, (n,)).copy()


def number(x: object, name: str, unit: str = "") -> float:
    """``x`` as a float: a real number (not a bool, not text), else one
    :class:`ConfigurationError` naming ``name``; finiteness is the caller's rule."""
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, float, np.integer, np.floating)):
        if not (isinstance(x, np.ndarray) and x.ndim == 0 and x.dtype.kind in "iuf"):
            raise ConfigurationError(
                f"{name}: expected a number{f' [{unit}]' if unit else ''}, got {x!r}"
            )
    return float(x)


def positive_time(x: float, name: str) -> float:
    """A time [s] as a float, checked finite and > 0."""
    try:
        value = float(x)
    except (TypeError, ValueError) as err:
        raise ConfigurationError(f"{name}: expected a number of seconds, got {x!r}") from err
    if not (math.isfinite(value) and value > 0):
        raise ConfigurationError(f"{name}: must be a finite time > 0 s, got {value}")
    return value


def time_vector(t: npt.ArrayLike, *, min_samples: int = 2) -> np.ndarray:
    """Return ``t`` as a finite, strictly increasing float vector, or raise a :class:`PinarmError`."""
    arr = np.asarray(t, dtype=np.float64)
    if arr.ndim != 1:
        raise ShapeError("t", (max(arr.size, min_samples),), arr.shape)
    if arr.size < min_samples:
        raise ConfigurationError(
            f"t: needs at least {min_samples} samples, got {arr.size}; give a longer time series"
        )
    if not np.isfinite(arr).all():
        raise NonFiniteError("t")
    steps = np.diff(arr)
    if (steps <= 0).any():
        k = int(np.argmax(steps <= 0))
        raise ConfigurationError(
            f"t: must be strictly increasing, but t[{k + 1}] = {arr[k + 1]:g} <= t[{k}] = {arr[k]:g}"
        )
    return arr


def sampled(x: npt.ArrayLike, n_samples: int, name: str) -> np.ndarray:
    """Return ``x`` as a finite float array of shape (N,) or (N, n) with N = ``n_samples``."""
    arr = np.asarray(x, dtype=np.float64)
    if arr.ndim not in (1, 2) or arr.shape[0] != n_samples:
        expected = (n_samples, *arr.shape[1:2])
        raise ShapeError(name, expected, arr.shape)
    if not np.isfinite(arr).all():
        raise NonFiniteError(name)
    return arr


# -- config files ---------------------------------------------------------------------------


def read_toml(path: str | Path) -> dict[str, Any]:
    """A TOML file's tables, read as :func:`read_text` reads and checked as :func:`_checked`
    checks: the one TOML reader (``pinarm compare``'s, ``pinarm sweep``'s and ``pinarm
    simulate --config``'s files are untrusted input).

    Raises:
        ConfigurationError: the file is missing, not a regular file, too large, not UTF-8, not
            TOML, or nested or numbered beyond the bounds.
    """
    path = Path(path)
    return _checked(_parse(path), path)


MAX_CONFIG_BYTES = 1 * 2**20
"""The largest config file read [bytes] (the study's full config takes about 3 kB)."""

MAX_NESTING = 8
"""The deepest nesting of tables and arrays a config may have (the study's is 2)."""

MAX_INT = 2**63
"""The largest magnitude of an integer in a config file."""


def read_text(path: Path, what: str = "config file") -> str:
    """The UTF-8 text of a regular file below :data:`MAX_CONFIG_BYTES`; never blocks on a FIFO
    or a device (they are refused before opening)."""
    try:
        info = os.stat(path)
    except OSError as err:
        raise ConfigurationError(f"{path}: cannot read the {what} ({err.strerror})") from err
    if not stat.S_ISREG(info.st_mode):
        raise ConfigurationError(f"{path}: not a regular file (a folder, pipe or device)")
    if info.st_size > MAX_CONFIG_BYTES:
        raise ConfigurationError(
            f"{path}: {info.st_size} bytes, larger than a {what} may be ({MAX_CONFIG_BYTES})"
        )
    try:
        raw = path.read_bytes()[: MAX_CONFIG_BYTES + 1]
    except OSError as err:
        raise ConfigurationError(f"{path}: cannot read the {what} ({err.strerror})") from err
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise ConfigurationError(
            f"{path}: the {what} is not UTF-8 text (byte {err.start}); save it as UTF-8"
        ) from None


def _parse(path: Path) -> dict[str, Any]:
    text = read_text(path)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ConfigurationError(f"{path}: not valid TOML: {err}") from err
    except RecursionError:  # tomllib recurses per level of nesting
        raise ConfigurationError(f"{path}: nested deeper than {MAX_NESTING} levels") from None


def _checked(data: dict[str, Any], path: Path) -> dict[str, Any]:
    """``data`` if its nesting and integers are within bounds (an iterative walk)."""
    stack: list[tuple[object, int]] = [(data, 0)]
    while stack:
        value, depth = stack.pop()
        if depth > MAX_NESTING:
            raise ConfigurationError(f"{path}: nested deeper than {MAX_NESTING} levels")
        if isinstance(value, dict):
            stack.extend((v, depth + 1) for v in value.values())
        elif isinstance(value, list):
            stack.extend((v, depth + 1) for v in value)
        elif isinstance(value, int) and not isinstance(value, bool) and abs(value) > MAX_INT:
            raise ConfigurationError(f"{path}: an integer with more than 19 digits; use a float")
    return data
