"""A live meshcat viewer bound to 127.0.0.1 that lives exactly as long as the session.

meshcat's own ``Visualizer()`` starts ``meshcat.servers.zmqserver`` as a separate process in a new
session, whose web server listens on every interface and which can outlive a crashed parent.
Here the same server (meshcat's ``ZMQWebSocketBridge``) runs in a thread of this process, with its
web port and its ZeroMQ port bound to 127.0.0.1 only; :meth:`LiveViewer.close` (or leaving the
``with`` block, or the interpreter's exit) stops it and frees both ports. No process is started.
"""

from __future__ import annotations

import asyncio
import atexit
import threading
import webbrowser
from types import TracebackType
from typing import Any

import umsgpack

from pinarm.errors import PinarmError
from pinarm.viz.recording import Recording

HOST = "127.0.0.1"


def _bridge_class() -> type:
    import tornado.web
    from meshcat.servers.zmqserver import ZMQWebSocketBridge

    class _LocalApplication(tornado.web.Application):
        """meshcat's web application, listening on 127.0.0.1 only."""

        servers: list[Any]

        def listen(self, port: int, address: str | None = None, **kwargs: Any) -> Any:
            server = super().listen(port, address=HOST, **kwargs)
            self.servers.append(server)
            return server

    class _LocalBridge(ZMQWebSocketBridge):
        def make_app(self) -> Any:
            app = super().make_app()
            local = _LocalApplication(app.wildcard_router.rules)
            local.servers = []
            return local

    return _LocalBridge


class LiveViewer:
    """A meshcat server in a background thread, on 127.0.0.1, with a client to publish to it.

    Use it as a context manager or call :meth:`close`; it is closed at interpreter exit too.

    Attributes:
        url: the page to open in a browser (``http://127.0.0.1:<port>/static/``).
        zmq_url: the server's ZeroMQ command socket (``tcp://127.0.0.1:<port>``).
    """

    def __init__(self) -> None:
        self._closed = True
        self._socket: Any = None
        self._ready = threading.Event()
        self._error: BaseException | None = None
        self._bridge: Any = None
        self._loop: Any = None
        self._thread = threading.Thread(target=self._serve, name="pinarm-meshcat", daemon=True)
        self._thread.start()
        self._ready.wait(30)
        if self._error is not None or self._bridge is None:
            raise PinarmError(f"could not start the meshcat server: {self._error}")
        self.url: str = self._bridge.web_url
        self.zmq_url: str = self._bridge.zmq_url
        import zmq

        self._socket = zmq.Context.instance().socket(zmq.REQ)
        self._socket.setsockopt(zmq.LINGER, 0)
        self._socket.connect(self.zmq_url)
        self._closed = False
        atexit.register(self.close)

    def _serve(self) -> None:
        try:
            asyncio.set_event_loop(asyncio.new_event_loop())
            self._bridge = _bridge_class()(host=HOST)
            self._loop = self._bridge.ioloop
        except BaseException as err:  # reported to the caller's thread
            self._error = err
            self._ready.set()
            return
        self._ready.set()
        self._loop.start()
        self._loop.close(all_fds=True)

    def publish(self, recording: Recording, *, play: bool = True) -> None:
        """Send a recording's scene and animation to the server (and every open browser).

        Args:
            recording: from :func:`pinarm.viz.record` or :func:`pinarm.viz.record_comparison`.
            play: start the animation as soon as a browser has the scene.
        """
        if self._closed:
            raise PinarmError("the live viewer is closed; start a new one with pinarm.viz.live()")
        _check_live(recording)
        for cmd in recording.commands:
            data = cmd.data
            if cmd.type == "set_animation":
                lowered = umsgpack.unpackb(data)
                lowered["options"]["play"] = play
                data = umsgpack.packb(lowered)
            self._socket.send_multipart([cmd.type.encode(), cmd.path.encode(), data])
            reply = self._socket.recv()
            if reply != b"ok":
                raise PinarmError(f"the meshcat server refused a {cmd.type}: {reply.decode()}")

    def request(self, what: str) -> bytes:
        """Send a bare request to the server (``"url"``, ``"get_scene"``) and return its reply."""
        self._socket.send(what.encode())
        reply: bytes = self._socket.recv()
        return reply

    def open(self) -> LiveViewer:
        """Open :attr:`url` in the default web browser."""
        webbrowser.open(self.url, new=2)
        return self

    def close(self) -> None:
        """Stop the server and free its ports; safe to call twice."""
        if self._closed:
            return
        self._closed = True
        self._socket.close(linger=0)
        bridge, loop = self._bridge, self._loop

        def shutdown() -> None:
            for ws in list(bridge.websocket_pool):
                ws.close()
            for server in bridge.app.servers:
                server.stop()
            bridge.zmq_stream.close()
            bridge.zmq_socket.close(linger=0)
            loop.stop()

        loop.add_callback(shutdown)
        self._thread.join(10)
        _wait_until_free(self.url, self.zmq_url)
        atexit.unregister(self.close)

    def __enter__(self) -> LiveViewer:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


def _wait_until_free(*urls: str, timeout: float = 5.0) -> None:
    """Return once nothing listens on the ports of ``urls`` any more (at most ``timeout`` s).

    ZeroMQ closes a listening socket in its I/O thread some time after ``close()`` returns; on a
    busy machine that can be later than the caller's next step, so :meth:`LiveViewer.close`
    waits for it: a closed viewer holds no port.
    """
    import socket
    import time
    from urllib.parse import urlparse

    ports = [p for p in (urlparse(u).port for u in urls) if p is not None]
    end = time.monotonic() + timeout
    while ports and time.monotonic() < end:
        busy = []
        for port in ports:
            with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
                # a port in TIME_WAIT (a closed HTTP connection) binds; a listening one does not
                probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
                try:
                    probe.bind((HOST, port))
                except OSError:
                    busy.append(port)
        ports = busy
        if ports:
            time.sleep(0.02)


def live(
    recording: Recording | None = None, *, open_browser: bool = False, play: bool = True
) -> LiveViewer:
    """Start a live meshcat viewer on 127.0.0.1 and publish ``recording`` to it.

    Args:
        recording: what to show (see :func:`pinarm.viz.record`); ``None`` starts an empty viewer
            to :meth:`~LiveViewer.publish` to later.
        open_browser: open the viewer's page in the default browser.
        play: start the animation when a browser shows the scene.

    Returns:
        The running :class:`LiveViewer`; close it (or use ``with``) to stop the server.
    """
    if recording is not None:
        _check_live(recording)  # before a server starts
    viewer = LiveViewer()
    try:
        if recording is not None:
            viewer.publish(recording, play=play)
        if open_browser:
            viewer.open()
    except BaseException:
        viewer.close()
        raise
    return viewer


def _check_live(recording: Recording) -> None:
    """Refuse a recording the live viewer cannot play: a ``record_batch`` page's ghosts are moved
    by the page's own script, which meshcat's viewer does not run (they would stand still)."""
    if recording.player and "ghosts" in recording.player:
        raise PinarmError(
            "a record_batch page moves its ghosts with its own script, which meshcat's live "
            "viewer does not run; save it (.save('batch.html')) or show it in a notebook"
        )
