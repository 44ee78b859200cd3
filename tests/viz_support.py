"""Helpers for the viz tests: read a page's embedded commands back, and small URDFs with odd parts."""

from __future__ import annotations

import base64
import hashlib
import re
import struct
import zlib
from pathlib import Path
from typing import Any
from xml.sax.saxutils import quoteattr

import numpy as np
import umsgpack
from scipy.spatial.transform import Rotation

HOSTILE = "</script><script>window.__pwned=1;alert(1)</script>"


def recorded_commands(rec: Any) -> list[dict[str, Any]]:
    """A recording's own commands (float64 tracks), as msgpack decodes them."""
    return [umsgpack.unpackb(c.data) for c in rec.commands]


def page_payload(page: str) -> str:
    """The page's embedded payload (base64 of the deflated scene)."""
    return page.split('var PAYLOAD = "', 1)[1].split('"', 1)[0]


def page_commands(page: str) -> list[dict[str, Any]]:
    """Decode the commands a page embeds, as msgpack decodes meshcat's, in page order."""
    from pinarm.viz.packing import unpack

    return unpack(page_payload(page))[0]


def page_player(page: str) -> dict[str, Any]:
    """The player's data a page embeds: clock, paths, panel."""
    from pinarm.viz.packing import unpack

    return dict(unpack(page_payload(page))[1]["player"])


def assert_self_contained(page: str) -> None:
    """The page's embedded viewer is meshcat 0.3.2's installed bundle, and nothing else in it
    names a URL, a socket or an external source: it plays offline from file://."""
    from pinarm.viz.html import viewer_path

    packed = page.split('var VIEWER = "', 1)[1].split('"', 1)[0]
    script = zlib.decompress(base64.b64decode(packed))
    installed = viewer_path().read_bytes()
    assert hashlib.sha256(script).hexdigest() == hashlib.sha256(installed).hexdigest()
    assert page.count("<script") == 1  # the player; it runs the viewer with the page's nonce
    rest = page.replace(packed, "")
    assert not re.search(r"(https?|wss?)://", rest)
    # the bundle names XHTML's namespace, and a socket URL only in Viewer.connect(), never called
    urls = set(re.findall(r"(?:https?|wss?)://[^\"' )]*", script.decode()))
    assert urls == {"http://www.w3.org/1999/xhtml", "ws://${location.host}`"}
    assert "connect(" not in rest
    assert "default-src 'none'" in rest and "connect-src" not in rest
    assert not re.search(r"\b(src|href)\s*=", rest)


def by_type(commands: list[dict[str, Any]], kind: str) -> list[dict[str, Any]]:
    return [c for c in commands if c["type"] == kind]


def transform(commands: list[dict[str, Any]], path: str) -> np.ndarray:
    """The last set_transform of a path, as a 4×4 matrix (meshcat sends column-major)."""
    matrices = [c["matrix"] for c in by_type(commands, "set_transform") if c["path"] == path]
    return np.array(matrices[-1], dtype=float).reshape(4, 4).T


def tracks(commands: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """The animation clips by path: {path: {"fps": ..., ".position": [(frame, value)], ...}}."""
    (anim,) = by_type(commands, "set_animation")
    out: dict[str, dict[str, Any]] = {}
    for entry in anim["animations"]:
        clip = entry["clip"]
        d: dict[str, Any] = {"fps": clip["fps"]}
        for track in clip["tracks"]:
            d[track["name"]] = [(k["time"], k["value"]) for k in track["keys"]]
        out[entry["path"]] = d
    return out


def pose(clip: dict[str, Any], frame: int) -> np.ndarray:
    """The 4×4 pose a clip gives at a frame, from its position and (x, y, z, w) quaternion keys."""
    times, positions = zip(*clip[".position"], strict=True)
    k = list(times).index(frame)
    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat(clip[".quaternion"][k][1]).as_matrix()
    T[:3, 3] = positions[k]
    return T


def write_stl(path: Path) -> Path:
    """A binary STL tetrahedron, written byte by byte."""
    v = [(0, 0, 0), (0.1, 0, 0), (0, 0.1, 0), (0, 0, 0.1)]
    faces = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    out = bytearray(b"pinarm test tetrahedron".ljust(80, b" "))
    out += struct.pack("<I", len(faces))
    for f in faces:
        out += struct.pack("<3f", 0, 0, 0)
        for i in f:
            out += struct.pack("<3f", *v[i])
        out += struct.pack("<H", 0)
    path.write_bytes(bytes(out))
    return path


def _link(name: str, visual: str = "") -> str:
    inertial = (
        '<inertial><origin xyz="0.2 0 0"/><mass value="1"/>'
        '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>'
    )
    return f"<link name={quoteattr(name)}>{inertial}{visual}</link>"


def _joint(i: int, parent: str, child: str, kind: str = "revolute", axis: str = "0 -1 0") -> str:
    limit = '<limit lower="-3" upper="3" effort="10" velocity="5"/>' if kind == "revolute" else ""
    return (
        f'<joint name="j{i}" type="{kind}"><parent link={quoteattr(parent)}/>'
        f'<child link={quoteattr(child)}/><origin xyz="0.3 0 0"/><axis xyz="{axis}"/>{limit}</joint>'
    )


def chain_urdf(
    names: list[str], visual: str, *, kind: str = "revolute", axis: str = "0 -1 0"
) -> str:
    """A serial chain from a link 'base': one joint per name, each link carrying ``visual``."""
    parts = ['<robot name="chain">', '<link name="base"/>']
    parent = "base"
    for i, name in enumerate(names):
        parts.append(_link(name, visual))
        parts.append(_joint(i, parent, name, kind, axis))
        parent = name
    parts.append("</robot>")
    return "\n".join(parts)


SPHERE = '<visual><origin xyz="0.2 0 0"/><geometry><sphere radius="0.05"/></geometry></visual>'
