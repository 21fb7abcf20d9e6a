"""The pages each client address may open on a class's server (``make serve``), paced: one
student's script loading the page in a loop cannot take the cores every other student's page is
drawn with. A server-side module: the settings name it (:mod:`gearlab.serving.settings`)."""

from __future__ import annotations

import inspect

from jupyter_server.auth.identity import PasswordIdentityProvider
from tornado.web import HTTPError
from traitlets import Float, Int, List, Unicode
from voila.handler import VoilaHandler

from gearlab.classroom import RateLimit

__all__ = ["PacedIdentityProvider"]


class PacedIdentityProvider(PasswordIdentityProvider):
    """Voila's identity provider (a server without a token: every visitor anonymous), which also
    paces the pages each client address opens: ``burst`` at once, then ``per_minute`` a minute
    (a token bucket per address, :class:`gearlab.classroom.RateLimit`). A page past that gets
    HTTP 429 and a message saying how long to wait, before any kernel is started or taken from the
    pool for it.

    Each page Voila serves costs a kernel and the notebook's run in it (a few CPU-seconds, ~250
    MB). Fifty plain GETs of the explorer from one script drew another student's first dashboard
    18x slower than alone on two cores (``benchmarks/bench_flood.py``): the server's cap on its
    kernels bounds the memory, not the cores. A student opening lessons one after another, or a
    few tabs at once, stays within the pace.

    Addresses in ``unpaced`` are not paced: the server's own machine (its instructor's browser,
    the load tests, and a reverse proxy on it, whose students all arrive from its address: pace
    them there, e.g. nginx's ``limit_req``).
    """

    per_minute = Float(6.0, config=True, help="pages a client address may open a minute, sustained")
    burst = Int(4, config=True, help="pages a client address may open at once after a pause")
    unpaced = List(Unicode(), ["127.0.0.1", "::1"], config=True,
                   help="client addresses not paced (the server's own machine)")

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._pages = RateLimit(per_minute=self.per_minute, burst=self.burst)

    async def get_user(self, handler):
        """The visitor (Voila's), once a page it asks for is within its address's pace.

        Raises
        ------
        tornado.web.HTTPError
            429, if ``handler`` serves a page and its client's address has opened ``burst`` pages
            in less than the time ``per_minute`` refills them.
        """
        user = super().get_user(handler)
        if inspect.isawaitable(user):
            user = await user
        address = handler.request.remote_ip
        if isinstance(handler, VoilaHandler) and handler.request.method == "GET" \
                and address not in self.unpaced and not self._pages.admit(address):
            wait = 60.0 / self.per_minute
            message = (f"Too many pages opened from your address at once: this server opens {self.burst} at once "
                       f"for each address, then one every {wait:.0f} s. Wait {wait:.0f} s, then reload this page.")
            self.log.warning("gearlab: a page for %s refused: past %d pages at once, %g a minute",
                             address, self.burst, self.per_minute)
            handler.current_user = user                     # (Voila's error page is drawn for them)
            raise HTTPError(429, message, reason=message)
        return user
