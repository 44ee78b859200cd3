"""Exceptions and warnings raised by pinarm.

Every error pinarm raises on purpose is a :class:`PinarmError`. Subclasses carry the data a caller
needs to react (the file, the element, the expected shape, the valid names), and their message says
what is wrong and what would fix it.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path

MAX_MESSAGE = 2000
"""The longest message [characters] an error carries; a name or value from a file that would
make it longer (a 100,000-character link name) is cut with "…"."""

_LONG_WORD = re.compile(r"""[^\s'"<>=,;:/()\[\]]{80,}""")
"""A run of 80 or more characters without a space or a delimiter: a name or a value from a file
(paths and sentences have separators); linear to find."""


_CONTROL = re.compile(r"[\x00-\x1f\x7f\x85\u2028\u2029]")


def listing(items: Sequence[object], limit: int = 6, sep: str = ", ") -> str:
    """``items`` joined with ``sep``, the ones past ``limit`` counted instead: ``"a, b, c … and 9
    more"`` (an error line names what matters and stays short without being cut)."""
    words = [str(i) for i in items]
    if len(words) <= limit + 1:
        return sep.join(words)
    return f"{sep.join(words[:limit])} … and {len(words) - limit} more"


def short(message: str) -> str:
    """``message`` on one line (control characters, such as a newline in a link's name, shown as
    escapes like ``\\n``), each word over 80 characters cut in its middle, at most
    :data:`MAX_MESSAGE` characters (its middle cut when longer)."""
    if _CONTROL.search(message):
        message = _CONTROL.sub(lambda m: repr(m[0])[1:-1], message)
    if len(message) <= 200:
        return message
    message = _LONG_WORD.sub(lambda m: f"{m[0][:40]}…{m[0][-8:]}", message)
    if len(message) > MAX_MESSAGE:
        half = MAX_MESSAGE // 2
        message = message[:half] + " … " + message[-half:]
    return message


class PinarmError(Exception):
    """Base class of every error raised by pinarm."""

    def __str__(self) -> str:
        return short(super().__str__())


class PinarmWarning(UserWarning):
    """Base class of every warning issued by pinarm."""


class MeshNotFoundWarning(PinarmWarning):
    """A mesh named by a URDF could not be found; the model loads, the visual is skipped."""


class MeshLoadWarning(PinarmWarning):
    """A mesh file named by a URDF exists but cannot be loaded (corrupt, not a mesh); the model
    loads, that visual or collision geometry is skipped."""


class URDFWarning(PinarmWarning):
    """Something in a URDF was ignored or reinterpreted the way urdfdom (ROS's parser) reads it;
    the model loads. The message names the file, the element and what was done."""


class PhysicsWarning(PinarmWarning):
    """A non-physical inertia (triangle inequality, negative principal moment) accepted because
    the arm was loaded with ``strict=False``; the message names the link and the size of the
    violation."""


class URDFError(PinarmError, ValueError):
    """A URDF file is unreadable, malformed, unsafe or physically implausible.

    Attributes:
        path: the URDF file (or ``"<string>"`` for XML given as text).
        element: the link or joint concerned, as ``"link 'name'"``, or ``None`` for the whole file.
        problem: what is wrong and what would fix it.
    """

    def __init__(self, path: str | Path, problem: str, element: str | None = None) -> None:
        self.path = str(path)
        self.element = element
        self.problem = problem
        where = f"{self.path}: {element}: " if element else f"{self.path}: "
        super().__init__(one_line(where + problem))


class XacroUnsafeError(URDFError):
    """A ``.xacro`` file asks for what pinarm's safe evaluator refuses: Python beyond arithmetic
    and ``math``, a file outside the allowed folders, an environment variable or argument the
    user did not pass. ``trust_xacro=True`` (``--trust-xacro``) expands it with the full xacro."""


class XacroLimitError(URDFError):
    """A ``.xacro`` file's expansion passed a limit of :data:`pinarm.arm.xacro_limits`.

    Attributes:
        limit: the attribute of the limit passed (``"max_seconds"``, ``"max_bytes"``,
            ``"max_depth"``, ``"max_files"``, ``"max_items"``, ``"max_int_bits"`` or
            ``"max_yaml_values"``).
    """

    def __init__(self, path: str | Path, problem: str, limit: str) -> None:
        self.limit = limit
        super().__init__(path, problem)


def one_line(text: str) -> str:
    """``text`` with its line breaks and other control characters escaped (``\\n``), so that a
    name read from a file cannot split a message over lines."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


class UnknownRobotError(PinarmError, KeyError):
    """A robot name that is neither a file nor a robot of the registry.

    Attributes:
        name: the name that was given.
        valid: the robot names that exist.
    """

    def __init__(self, name: str, valid: Sequence[str]) -> None:
        self.name = name
        self.valid = tuple(valid)
        super().__init__(name)

    def __str__(self) -> str:
        return short(
            f"unknown robot {self.name!r}: not a URDF file and not one of the robots shipped by "
            f"example-robot-data that pinarm knows: {listing(self.valid, 12)} "
            "(pinarm.robot_names() lists them all). "
            "Give a path to a .urdf file or one of these names."
        )


class FrameNotFound(PinarmError, KeyError):
    """A frame name that the arm's model does not have.

    Attributes:
        name: the name that was asked for.
        frames: the frame names that exist.
    """

    def __init__(self, name: str, frames: Sequence[str]) -> None:
        self.name = name
        self.frames = tuple(frames)
        super().__init__(name)

    def __str__(self) -> str:
        return short(
            f"frame {self.name!r} does not exist; the arm's frames are: {listing(self.frames, 12)}"
        )


class ShapeError(PinarmError, ValueError):
    """An array of the wrong shape, e.g. a joint vector of the wrong length.

    Attributes:
        name: what the array is (``"q"``, ``"kp"``).
        expected: the expected shape.
        got: the shape that came.
        what: for entries that are not real numbers, what was expected and what came.
    """

    def __init__(
        self, name: str, expected: tuple[int, ...], got: tuple[int, ...], what: str | None = None
    ) -> None:
        self.name = name
        self.expected = expected
        self.got = got
        if what is None:
            message = f"{name}: expected shape {expected}, got {got}"
        else:  # the shape may be right but the entries are not numbers
            message = f"{name}: expected shape {expected} of {what}"
        super().__init__(message)


class NonFiniteError(PinarmError, ValueError):
    """An input holds NaN or infinity where finite numbers are required."""

    def __init__(self, name: str, problem: str | None = None) -> None:
        self.name = name
        super().__init__(
            f"{name}: {problem or 'holds NaN or infinity; every entry must be a finite number'}"
        )


class ConfigurationError(PinarmError, ValueError):
    """An invalid parameter: a negative gain, a non-positive time step, an unknown option."""


class MissingDependencyError(PinarmError, ImportError):
    """An optional feature needs a package or program that is not installed.

    Attributes:
        feature: what needs it (e.g. ``"video export"``).
        install: the command that installs it (e.g. ``pip install 'pinarm[video]'``).
    """

    def __init__(self, feature: str, missing: str, install: str) -> None:
        self.feature = feature
        self.install = install
        super().__init__(f"{feature} needs {missing}, which is not installed: {install}")
