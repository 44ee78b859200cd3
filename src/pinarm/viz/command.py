"""One meshcat command, encoded: what the recording window keeps and the page embeds."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Command:
    """One meshcat command, encoded as meshcat's server receives it.

    Attributes:
        type: ``"set_object"``, ``"set_transform"``, ``"set_property"``, ``"set_animation"`` or
            ``"delete"``.
        path: the scene path, ``"/meshcat/..."`` (empty for an animation).
        data: the msgpack encoding of the lowered command.
    """

    type: str
    path: str
    data: bytes
