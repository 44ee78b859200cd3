"""The live viewer: 127.0.0.1 only, serves the published scene, and leaves nothing behind."""

from __future__ import annotations

import base64
import re
import threading
import urllib.request

import numpy as np
import psutil
import umsgpack

import pinarm
import pinarm.viz as viz


def listening(proc: psutil.Process) -> set[tuple[str, int]]:
    return {
        (c.laddr.ip, c.laddr.port)
        for c in proc.net_connections("inet")
        if c.status == psutil.CONN_LISTEN
    }


def test_live_viewer_binds_localhost_serves_the_scene_and_stops_cleanly() -> None:
    """Start, publish, stop: only 127.0.0.1 listened, the server kept the recorded scene, and
    afterwards no listening socket, thread or child process remains."""
    me = psutil.Process()
    before = listening(me)
    # children started earlier in the session (multiprocessing's resource tracker, which lives
    # as long as this process once a Dask or process-pool test started it) are not ours
    children = {p.pid for p in me.children(recursive=True)}
    threads = set(threading.enumerate())
    arm = pinarm.load_arm()
    t = np.linspace(0, 1, 11)
    rec = viz.record(arm, t, np.stack([t, -t], axis=1))
    with viz.live(rec) as viewer:
        during = listening(me) - before
        assert len(during) == 2 and {ip for ip, _ in during} == {"127.0.0.1"}
        assert viewer.url.startswith("http://127.0.0.1:")
        with urllib.request.urlopen(viewer.url, timeout=10) as response:
            assert b"MeshCat.Viewer" in response.read()
        scene = viewer.request("get_scene").decode()
        served = [
            base64.b64decode(s) for s in re.findall(r"octet-binary;base64,([A-Za-z0-9+/=]+)", scene)
        ]
        kept = [c.data for c in rec.commands if c.type != "set_animation"]
        assert sorted(
            s for s in served if umsgpack.unpackb(s)["type"] != "set_animation"
        ) == sorted(kept)
        (anim,) = [
            umsgpack.unpackb(s) for s in served if umsgpack.unpackb(s)["type"] == "set_animation"
        ]
        assert anim["options"]["play"] is True
    assert listening(me) == before
    assert {p.pid for p in me.children(recursive=True)} <= children
    assert set(threading.enumerate()) <= threads
