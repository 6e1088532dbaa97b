"""meshcat's own server (its ``ZMQWebSocketBridge``), bound to one address.

meshcat 0.3.2's server listens for browsers on every interface (tornado's ``listen(port)``
with no address), whatever its ``host`` says. This entry point runs the same bridge class with
its web server bound to ``--host`` (default 127.0.0.1, loopback only), so nothing outside this
machine can reach the viewer unless the user asks for it. Its page carries the caption box of
:mod:`impedance_lab.viz.hud` (the run's name, the time, a legend).

    python -m impedance_lab.viz.server --host 127.0.0.1
"""

from __future__ import annotations

import argparse
import functools
from pathlib import Path


def _bridge_class():
    """meshcat's ``ZMQWebSocketBridge`` with its web server bound to its ``host`` and its
    viewer page carrying the caption box (meshcat and tornado imported here, in the server
    process only)."""
    import tornado.web
    from meshcat.servers.zmqserver import (
        VIEWER_HTML,
        VIEWER_ROOT,
        StaticFileHandlerNoCache,
        WebSocketHandler,
        ZMQWebSocketBridge,
    )

    from .hud import inject_hud

    class ViewerPage(tornado.web.RequestHandler):
        """meshcat's viewer page with the caption box (run name, time, legend) added."""

        def get(self, _name: str | None = None) -> None:
            with open(Path(VIEWER_ROOT) / VIEWER_HTML, encoding="utf-8") as fh:
                page = inject_hud(fh.read())
            self.set_header("Content-Type", "text/html; charset=utf-8")
            self.set_header("Cache-Control", "no-store, no-cache, must-revalidate, max-age=0")
            self.finish(page)

    class BoundBridge(ZMQWebSocketBridge):
        def make_app(self):
            app = tornado.web.Application(
                [
                    (r"/static/(index\.html)?", ViewerPage),
                    (
                        r"/static/(.*)",
                        StaticFileHandlerNoCache,
                        {"path": VIEWER_ROOT, "default_filename": VIEWER_HTML},
                    ),
                    (r"/", WebSocketHandler, {"bridge": self}),
                ]
            )
            app.listen = functools.partial(app.listen, address=self.host)
            return app

    return BoundBridge


def main(argv: list[str] | None = None) -> None:
    """Start the bridge; print ``zmq_url=…`` and ``web_url=…`` as meshcat's server does, then
    ``clients=N`` whenever the number of connected browser pages changes."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--host", default="127.0.0.1", help="address to bind (default loopback)")
    args = parser.parse_args(argv)
    BoundBridge = _bridge_class()
    bridge = BoundBridge(host=args.host)
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)

    from tornado.ioloop import PeriodicCallback

    connected = [0]

    def report_clients() -> None:  # "clients=N" whenever the number of open pages changes
        n = len(bridge.websocket_pool)
        if n != connected[0]:
            connected[0] = n
            print(f"clients={n}", flush=True)

    PeriodicCallback(report_clients, 100).start()
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    main()
