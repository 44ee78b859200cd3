"""Pinocchio's C++ URDF parsers, their stderr caught, and a sanity check of the model they build.

urdfdom reports a malformed element by printing ``Error: …`` to file descriptor 2 and carrying on
without it. :func:`call_parser` catches that text around each call into Pinocchio's parsers
(:func:`captured_stderr`), so that it becomes a :class:`~pinarm.errors.URDFError` or a warning
instead of raw C++ output on the user's terminal. :func:`check_mass_matrix` refuses a model whose
mass matrix is singular or not finite.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
import warnings
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import TypeVar

import numpy as np
import pinocchio as pin

from pinarm.errors import PinarmWarning, URDFError, URDFWarning

T = TypeVar("T")


@dataclass
class Captured:
    """The text printed on stderr while the context was active (set when it exits)."""

    text: str = ""
    lines: list[str] = field(default_factory=list)

    @property
    def errors(self) -> list[str]:
        """The lines that report an error (``Error: …``), without the ``at line …`` locations."""
        return [line.split(":", 1)[1].strip() for line in self.lines if line.startswith("Error")]


@contextlib.contextmanager
def captured_stderr() -> Iterator[Captured]:
    """Redirect file descriptor 2 to a temporary file for the duration of the block.

    Where the descriptor cannot be redirected (no fd 2), nothing is captured.
    """
    result = Captured()
    try:
        sys.stderr.flush()
        saved = os.dup(2)
    except (OSError, ValueError):
        yield result
        return
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield result
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            result.text = sink.read().decode(errors="replace")
            result.lines = [line.strip() for line in result.text.splitlines() if line.strip()]


def call_parser(path: str, what: str, parse: Callable[[], T], *, strict: bool = True) -> T:
    """Run one of Pinocchio's URDF parsers with its C++ output caught.

    An exception, or (with ``strict``) an ``Error`` line that urdfdom prints when it skips an
    element, becomes a :class:`URDFError`; other output becomes a :class:`PinarmWarning`
    (:class:`URDFWarning` for the skipped elements when not ``strict``).
    """
    failure: Exception | None = None
    with captured_stderr() as cpp:
        try:
            result = parse()
        except (RuntimeError, ValueError) as err:
            failure = err
    if failure is None and cpp.errors and not strict:
        warnings.warn(
            f"{path}: Pinocchio's URDF parser skipped what it could not read (strict=False): "
            f"{'; '.join(cpp.errors)}",
            URDFWarning,
            stacklevel=4,
        )
        return result
    if failure is not None or cpp.errors:
        reason = "; ".join(cpp.errors) or str(failure)
        raise URDFError(path, f"Pinocchio could not {what}: {reason}") from failure
    if cpp.lines:
        warnings.warn(
            f"{path}: Pinocchio's URDF parser said: {' '.join(cpp.lines)}",
            PinarmWarning,
            stacklevel=4,
        )
    return result


def check_mass_matrix(model: pin.Model, path: str) -> None:
    """Refuse a model whose mass matrix is singular at every one of a few configurations."""
    data = model.createData()
    rng = np.random.default_rng(0)
    q0 = pin.neutral(model)
    for _ in range(3):
        q = pin.integrate(model, q0, rng.uniform(-1.0, 1.0, model.nv))
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        if (
            not np.isfinite(M).all()
            or not np.isfinite(pin.computeGeneralizedGravity(model, data, q)).all()
        ):
            raise URDFError(
                path,
                "the mass matrix or the gravity torque overflows (not finite): some mass, inertia "
                "or length is far too large; check the units (kg, kg·m², m)",
            )
        eig = np.linalg.eigvalsh(M)
        if eig.min() > 1e-12 * max(eig.max(), 1e-300):
            return
    weak = int(np.argmin(np.abs(np.diag(M))))
    raise URDFError(
        path,
        "the mass matrix is singular: some joint moves no mass or inertia (for example a point "
        "mass on its own axis), so forward dynamics is undefined. Give the links beyond it "
        "rotational inertia or move their masses off the axis.",
        f"joint '{model.names[weak + 1]}'",
    )
