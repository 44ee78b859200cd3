"""Import meshcat without its import-time deprecation warning about ``zmq.eventloop.ioloop``.

meshcat 0.3.2's server module (imported by ``meshcat.visualizer``) imports a pyzmq module that
warns on import; the warning is about meshcat's code, not the caller's, so it is silenced once.
"""

import warnings

with warnings.catch_warnings():
    warnings.filterwarnings("ignore", message="zmq.eventloop.ioloop is deprecated")
    import meshcat.visualizer  # noqa: F401
