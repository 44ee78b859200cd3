"""An in-process meshcat window that records commands the way meshcat's server keeps its scene.

``meshcat.Visualizer(window=Recorder())`` sends every command to :meth:`Recorder.send` instead of a
ZeroMQ socket. The recorder keeps the same scene tree as meshcat 0.3.2's
``ZMQWebSocketBridge`` (``meshcat/servers/zmqserver.py``): per path the last object, its properties,
the last transform and the animation, with a ``delete`` removing a subtree. :meth:`commands` replays
the tree as msgpack-encoded commands, ready for a static page or a live server.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import umsgpack

from pinarm.errors import PinarmError
from pinarm.viz.command import Command
from pinarm.viz.html import page


@dataclass
class _Node:
    object: Command | None = None
    properties: list[Command] = field(default_factory=list)
    transform: Command | None = None
    children: dict[str, _Node] = field(default_factory=dict)

    def find(self, path: list[str]) -> _Node:
        node = self
        for name in path:
            node = node.children.setdefault(name, _Node())
        return node

    def walk(self) -> Iterator[_Node]:
        yield self
        for child in self.children.values():
            yield from child.walk()


def split_path(path: str) -> list[str]:
    """A meshcat path's segments, as meshcat's server and viewer split it (empty parts dropped)."""
    return [part for part in path.split("/") if part]


class Recorder:
    """A meshcat window with no server: it records the scene tree that meshcat's server would keep.

    Pass it as ``meshcat.Visualizer(window=Recorder())``; Pinocchio's
    ``MeshcatVisualizer.initViewer(viewer=...)`` accepts that visualizer.
    """

    def __init__(self) -> None:
        self._tree = _Node()
        self._animation: Command | None = None

    def send(self, command: Any) -> None:
        """Record a meshcat command (any object with ``lower()``, as ``ViewerWindow.send`` takes)."""
        lowered = command.lower()
        kind = str(lowered["type"])
        path = str(lowered.get("path", ""))
        cmd = Command(kind, path, umsgpack.packb(lowered))
        segments = split_path(path)
        if kind == "set_object":
            node = self._tree.find(segments)
            node.object = cmd
            node.properties = []
        elif kind == "set_transform":
            self._tree.find(segments).transform = cmd
        elif kind == "set_property":
            self._tree.find(segments).properties.append(cmd)
        elif kind == "set_animation":
            self._animation = cmd
        elif kind == "delete":
            self._delete(segments)
        else:
            raise PinarmError(
                f"meshcat command {kind!r} cannot be recorded; this meshcat version is not "
                "supported by pinarm.viz (it needs meshcat 0.3.2)"
            )

    def _delete(self, segments: list[str]) -> None:
        if not segments:
            self._tree = _Node()
            return
        parent = self._tree.find(segments[:-1])
        parent.children.pop(segments[-1], None)

    def commands(self) -> list[Command]:
        """The scene as commands, in meshcat's order (tree walk: object, properties, transform),
        with the animation last so that every object it moves exists when it starts."""
        out: list[Command] = []
        for node in self._tree.walk():
            if node.object is not None:
                out.append(node.object)
            out.extend(node.properties)
            if node.transform is not None:
                out.append(node.transform)
        if self._animation is not None:
            out.append(self._animation)
        return out

    # Visualizer methods that a window may be asked for; a recorder has no browser behind it.
    def wait(self) -> str:
        """Return at once: nothing connects to a recorder."""
        return "ok"

    def get_scene(self) -> str:
        """The self-contained static page of the scene (what ``Visualizer.static_html()`` returns)."""
        return page(self.commands())
