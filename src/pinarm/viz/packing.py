"""The page's payload: meshcat commands and the plot panel's data, compact and deflated.

A page embeds one base64 string: the zlib (``deflate``) stream of a 4-byte little-endian length,
a JSON document and a binary buffer. The JSON holds the commands as meshcat's msgpack decodes
them, except that every typed array and every animation track is a reference into the buffer:

- ``{"@": ["f32", offset, n]}``: a Float32Array, byte-shuffled (all first bytes, then all second bytes
  …), which deflates smooth data well; lossless.
- ``{"@": ["q16", offset, n, size, lo, step]}``: an indexed mesh's vertex positions quantised to
  16 bits per axis over the mesh's bounding box, value = lo + step · u, sent as the differences
  of consecutive u modulo 2^16 (shuffled). The error is at most step / 2 = extent /
  131 070 of the mesh's own box (UR5's largest link: 4 µm), far below a pixel for any view that
  shows the whole mesh on a screen narrower than 65 000 px.
- ``{"@": ["u16" | "u32" | "u8" | "i32", offset, n, type]}``: integers (indices are sent as 16 bits when
  they fit, as differences modulo 2^16 like ``q16``), restored as the original ``type``.
- in the extra fields (the player's data), a numpy array is a ``f32`` reference and a
  :class:`Quantised` array of shape (rows, columns) is a ``q16`` one with ``size`` = columns
  (each column over its own range, differences taken down the rows: a batch page's poses and
  curves, row = time);
- an animation track's ``keys`` become ``times`` and ``values`` (Float32Array, as three.js keeps
  them anyway), which ``THREE.AnimationClip.parse`` takes as they are.

The page's script (``player.js``) inflates with the browser's ``DecompressionStream`` and hands
each command to ``viewer.handle_command``; :func:`unpack` is the same decoder in Python, for tests.
"""

from __future__ import annotations

import base64
import json
import struct
import zlib
from collections.abc import Sequence
from typing import Any

import numpy as np
import umsgpack

from pinarm.viz.command import Command

_TYPES = {0x12: ("Uint8Array", "u1"), 0x15: ("Int32Array", "<i4"), 0x16: ("Uint32Array", "<u4")}
_FLOAT32 = 0x17
_CODES = {name: code for code, (name, _) in _TYPES.items()} | {"Float32Array": _FLOAT32}


class Quantised:
    """An array (rows, columns) that the page may hold at 16 bits per value: each column over its
    own range (error at most half its range / 65 535), differences taken down the rows."""

    def __init__(self, values: np.ndarray) -> None:
        self.values = np.asarray(values, dtype=float)
        if self.values.ndim != 2:
            raise ValueError(f"Quantised: expected a 2-D array, got shape {self.values.shape}")


def deflate64(data: bytes) -> str:
    """``data`` deflated (zlib format, level 9) and base64-encoded."""
    return base64.b64encode(zlib.compress(data, 9)).decode("ascii")


class _Buffer:
    """The binary part; an array met twice (the same arm in every run of a comparison) is
    stored once and referenced twice."""

    def __init__(self) -> None:
        self.data = bytearray()
        self.seen: dict[bytes, int] = {}

    def add(self, raw: bytes) -> int:
        if raw in self.seen:
            return self.seen[raw]
        offset = len(self.data)
        self.data += raw
        self.data += b"\0" * (-len(self.data) % 4)
        self.seen[raw] = offset
        return offset

    def q16(self, values: np.ndarray) -> dict[str, Any]:
        """``values`` (rows, columns), each column quantised to 16 bits over its own range (its
        low end and step written to 9 significant digits: 1e-9 of the value, far below a step)."""
        v = np.asarray(values, dtype=float)
        size = v.shape[1]
        if v.size == 0:
            return self.f32(v)
        lo = v.min(axis=0)
        step = (v.max(axis=0) - lo) / 65535.0
        step[step == 0] = 1.0
        u = np.rint((v - lo) / step).astype(np.int64)
        raw = _shuffle(_delta(u), 2)
        short = [float(f"{x:.9g}") for x in lo], [float(f"{x:.9g}") for x in step]
        return {"@": ["q16", self.add(raw), int(v.size), size, *short]}

    def f32(self, values: np.ndarray) -> dict[str, Any]:
        v = np.ascontiguousarray(values, dtype="<f4").reshape(-1)
        return {"@": ["f32", self.add(_shuffle(v.tobytes(), 4)), int(v.size)]}


def _shuffle(raw: bytes, width: int) -> bytes:
    return np.frombuffer(raw, np.uint8).reshape(-1, width).T.tobytes()


def _delta(u: np.ndarray) -> bytes:
    """Integers below 2^16 (along axis 0 of an (n,) or (n, k) array) as their differences
    modulo 2^16, which deflate better: neighbouring vertices and indices are close."""
    return (np.diff(u, axis=0, prepend=0) % 65536).astype("<u2").tobytes()


def _undelta(raw: bytes, size: int) -> np.ndarray:
    d = np.frombuffer(raw, "<u2").astype(np.int64).reshape(-1, size)
    return (np.cumsum(d, axis=0) % 65536).reshape(-1)


def _unshuffle(raw: bytes, width: int) -> bytes:
    return np.frombuffer(raw, np.uint8).reshape(width, -1).T.tobytes()


def pack(commands: Sequence[Command], extra: dict[str, Any] | None = None) -> str:
    """The page's payload (base64) for ``commands`` and the JSON-ready ``extra`` (the panel)."""
    buf = _Buffer()
    skeleton = [_encode(umsgpack.unpackb(c.data), buf) for c in commands]
    doc = json.dumps(
        {"commands": skeleton, **_encode(extra or {}, buf)}, separators=(",", ":"), allow_nan=False
    ).encode()
    doc += b" " * (-(len(doc) + 4) % 4)
    return deflate64(struct.pack("<I", len(doc)) + doc + bytes(buf.data))


def _encode(obj: Any, buf: _Buffer) -> Any:
    if isinstance(obj, dict):
        if _is_mesh(obj):  # an indexed triangle mesh: its vertices are quantised
            attributes = {
                k: {**v, "array": _quantised(v, buf)} if k == "position" else _encode(v, buf)
                for k, v in obj["attributes"].items()
            }
            rest = {k: _encode(v, buf) for k, v in obj.items() if k != "attributes"}
            return {**rest, "attributes": attributes}
        if "keys" in obj and isinstance(obj["keys"], list) and "name" in obj:
            return _track(obj, buf)
        return {k: _encode(v, buf) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_encode(v, buf) for v in obj]
    if isinstance(obj, umsgpack.Ext):
        return _ext(obj, buf)
    if isinstance(obj, bytes | bytearray):
        return {"@": ["u8", buf.add(bytes(obj)), len(obj), "bytes"]}
    if isinstance(obj, Quantised):
        return buf.q16(obj.values)
    if isinstance(obj, np.ndarray):
        return buf.f32(obj)
    return obj


def _is_mesh(obj: dict[str, Any]) -> bool:
    position = obj.get("attributes", {}).get("position") if "index" in obj else None
    if not isinstance(position, dict):
        return False
    a = position.get("array")
    return isinstance(a, umsgpack.Ext) and a.type == _FLOAT32 and position.get("itemSize") == 3


def _quantised(obj: dict[str, Any], buf: _Buffer) -> dict[str, Any]:
    size = int(obj["itemSize"])
    return buf.q16(np.frombuffer(obj["array"].data, "<f4").astype(float).reshape(-1, size))


def _ext(ext: umsgpack.Ext, buf: _Buffer) -> dict[str, Any]:
    if ext.type == _FLOAT32:
        return buf.f32(np.frombuffer(ext.data, "<f4"))
    if ext.type not in _TYPES:
        raise ValueError(f"meshcat sent a msgpack extension {ext.type:#x} that pages cannot hold")
    name, dtype = _TYPES[ext.type]
    values = np.frombuffer(ext.data, dtype)
    if name == "Uint32Array" and (values.size == 0 or values.max() < 65536):
        raw = _shuffle(_delta(values.astype(np.int64)), 2)
        return {"@": ["u16", buf.add(raw), int(values.size), name]}
    kind = {"Uint8Array": "u8", "Int32Array": "i32", "Uint32Array": "u32"}[name]
    return {"@": [kind, buf.add(values.tobytes()), int(values.size), name]}


def _track(track: dict[str, Any], buf: _Buffer) -> dict[str, Any]:
    keys = track["keys"]
    times = np.array([k["time"] for k in keys], dtype=float)
    values = np.array([k["value"] for k in keys], dtype=float).reshape(len(keys), -1)
    out = {k: v for k, v in track.items() if k != "keys"}
    out["times"] = buf.f32(times)
    out["values"] = buf.f32(values)
    return out


def unpack(payload: str) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """Decode a payload back to the commands as ``umsgpack.unpackb`` gives them (typed arrays as
    ``umsgpack.Ext``, tracks with ``keys``; quantised values restored) and the extra fields."""
    raw = zlib.decompress(base64.b64decode(payload))
    (n,) = struct.unpack_from("<I", raw)
    doc = json.loads(raw[4 : 4 + n])
    binary = raw[4 + n :]
    commands = [_decode(c, binary) for c in doc.pop("commands")]
    return commands, _decode(doc, binary)


def _decode(obj: Any, binary: bytes) -> Any:
    if isinstance(obj, dict):
        if set(obj) == {"@"}:
            return _restore(obj["@"], binary)
        if "times" in obj and "values" in obj:
            times = _array(obj["times"]["@"], binary)
            values = _array(obj["values"]["@"], binary).reshape(len(times), -1)
            rest = {k: v for k, v in obj.items() if k not in ("times", "values")}
            keys = [
                {"time": float(t), "value": [float(x) for x in v]}
                for t, v in zip(times, values, strict=True)
            ]
            return {**rest, "keys": keys}
        return {k: _decode(v, binary) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_decode(v, binary) for v in obj]
    return obj


def _restore(ref: list[Any], binary: bytes) -> Any:
    kind = ref[0]
    if kind in ("f32", "q16"):
        return umsgpack.Ext(_FLOAT32, _array(ref, binary).astype("<f4").tobytes())
    values = _array(ref, binary)
    if ref[3] == "bytes":
        return values.tobytes()
    name = ref[3]
    return umsgpack.Ext(_CODES[name], values.astype(dict(_TYPES.values())[name]).tobytes())


def _array(ref: list[Any], binary: bytes) -> np.ndarray:
    kind, offset, n = ref[0], int(ref[1]), int(ref[2])
    if kind == "f32":
        return np.frombuffer(_unshuffle(binary[offset : offset + 4 * n], 4), "<f4").astype(float)
    if kind == "q16":
        size = int(ref[3])
        u = _undelta(_unshuffle(binary[offset : offset + 2 * n], 2), size).reshape(-1, size)
        return (np.asarray(ref[4]) + np.asarray(ref[5]) * u).reshape(-1)
    if kind == "u16":
        return _undelta(_unshuffle(binary[offset : offset + 2 * n], 2), 1)
    dtype = {"u32": "<u4", "u8": "u1", "i32": "<i4"}[kind]
    width = np.dtype(dtype).itemsize
    return np.frombuffer(binary[offset : offset + width * n], dtype)
