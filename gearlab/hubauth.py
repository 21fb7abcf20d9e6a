"""The doors of ``make hub`` (deploy/jupyterhub_config.py): who logs in, as whom each student's
server runs, and what that server lets a page do.

* :class:`ClassAuthenticator`: students log in with the class's shared password, the instructor
  (the admin) with a password of their own; names are normalised before any rule applies; failed
  logins are throttled per name and per client; logging out ends every session of that user.
* :class:`ClassSpawner`: each student's server runs as an unprivileged system user of its own
  (``gearlab-<name>``, created on the first login) with a private home.
* :class:`VoilaOnlyAuthorizer`: a student's server serves Voila's pages and their widgets' kernel
  connection, and refuses the REST API that would start a kernel or read and run code.

The hub imports the first two, each student's server the third (a server-side module, as
:mod:`gearlab.serving.meter`).
"""

from __future__ import annotations

import asyncio
import hashlib
import hmac
import os
import pwd
import re
import shutil
import time
import unicodedata
from pathlib import Path

from jupyter_server.services.kernels.websocket import KernelWebsocketHandler
from jupyterhub.auth import Authenticator
from jupyterhub.handlers.login import LogoutHandler
from jupyterhub.singleuser.extension import JupyterHubAuthorizer
from jupyterhub.spawner import LocalProcessSpawner, set_user_setuid
from jupyterhub.utils import new_token
from traitlets import Callable, Float, Integer, Unicode

__all__ = ["ClassAuthenticator", "ClassLogoutHandler", "ClassSpawner", "VoilaOnlyAuthorizer", "normalize"]

#: a user name after normalisation: what a system account takes (``gearlab-`` + 24 ≤ 32 characters)
NAME_PATTERN = r"[a-z0-9][a-z0-9_-]{0,23}"


def normalize(name: str) -> str:
    """A user name as every rule sees it: NFKC (full-width letters are letters), stripped,
    case-folded."""
    return unicodedata.normalize("NFKC", name).strip().casefold()


class ClassAuthenticator(Authenticator):
    """Students: any valid name and the class password; the admins (``admin_users``): their own
    password only. A name is normalised (NFKC, stripped, case-folded) before anything else, so
    ``" INSTRUCTOR\\t"`` is the instructor and never logs in with the class password.

    A name or a client (its address) failing ``failures_allowed`` / ``client_failures_allowed``
    times in a row is refused, even with the right password, for ``lockout`` s, doubling with
    each further failure up to ``max_lockout`` s; a name's count ends with its next login, a
    client's ``max_lockout`` s after its last failure. Every refusal is logged.
    """

    class_password = Unicode(config=True, help="the students' shared password")
    admin_password = Unicode(config=True, help="the admins' password: never the class's")
    failures_allowed = Integer(5, config=True, help="failed logins of one name before a lockout")
    client_failures_allowed = Integer(20, config=True,
                                      help="failed logins from one address (any names) before a lockout")
    lockout = Float(30.0, config=True, help="the first lockout, s")
    max_lockout = Float(900.0, config=True, help="the longest lockout, s")
    clock = Callable(time.monotonic, help="the time, s (a test passes its own)")

    username_pattern = Unicode(NAME_PATTERN, config=True)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._failures: dict[tuple[str, str], tuple[int, float]] = {}

    def normalize_username(self, username: str) -> str:
        return normalize(username)

    def validate_username(self, username: str) -> bool:
        return re.fullmatch(self.username_pattern, username) is not None

    def _locked_for(self, key: tuple[str, str], now: float) -> float:
        count, last = self._failures.get(key, (0, 0.0))
        allowed = self.failures_allowed if key[0] == "name" else self.client_failures_allowed
        if count < allowed:
            return 0.0
        return max(0.0, last + min(self.lockout * 2.0 ** (count - allowed), self.max_lockout) - now)

    def _failed(self, key: tuple[str, str], now: float) -> None:
        count, last = self._failures.get(key, (0, 0.0))
        self._failures[key] = (count + 1 if now - last < self.max_lockout else 1, now)
        if len(self._failures) > 10_000:           # names made up by the thousand: keep the recent
            self._failures = {k: v for k, v in self._failures.items() if now - v[1] < self.max_lockout}

    async def authenticate(self, handler, data: dict) -> str | None:
        name = self.normalize_username(data.get("username", ""))
        client = handler.request.remote_ip if handler is not None else ""
        keys = (("name", name), ("client", client))
        now = self.clock()
        wait = max(self._locked_for(key, now) for key in keys)
        if wait:
            self.log.warning("login of %.40r from %s refused: too many failed logins, %.0f s to wait",
                             name, client, wait)
            return None
        valid = self.validate_username(name)
        expected = self.admin_password if name in self.admin_users else self.class_password
        given = data.get("password", "")
        if valid and expected and hmac.compare_digest(given.encode(), expected.encode()):
            self._failures.pop(keys[0], None)
            return name
        for key in keys if valid else keys[1:]:     # a name that can never log in counts for its client
            self._failed(key, now)
        self.log.warning("login of %.40r from %s refused: %s", name, client,
                         "wrong password" if valid else "not a valid user name")
        return None

    def get_handlers(self, app) -> list:
        return [*super().get_handlers(app), ("/logout", ClassLogoutHandler)]


class ClassLogoutHandler(LogoutHandler):
    """JupyterHub's logout (its cookies cleared, its servers stopped with ``shutdown_on_logout``),
    which also ends every other session of that user: a new cookie id (the hub's login cookie of
    every browser no longer names anyone) and every token of theirs deleted (a single-user
    server's cookie holds one). On a class's shared machines a copied cookie dies with logout."""

    async def handle_logout(self) -> None:
        user = self.current_user
        if user is None:
            return
        user.orm_user.cookie_id = new_token()
        for token in list(user.orm_user.api_tokens):
            self.db.delete(token)
        self.db.commit()
        self.log.info("every session of %s ended", user.name)


def _numba_subpath(source_dir: Path) -> str:
    """Where numba keeps the cache of a module in ``source_dir`` under ``NUMBA_CACHE_DIR`` (its
    ``_CacheLocator.get_suitable_cache_subpath``)."""
    return f"{source_dir.name}_{hashlib.sha1(str(source_dir).encode()).hexdigest()}"


class ClassSpawner(LocalProcessSpawner):
    """The local spawner, each student's server run as the system user ``gearlab-<name>`` with a
    home ``<homes>/<name>`` (mode 0700) of its own, both made on the student's first login; the
    hub's compiled numba kernels are copied into it (numba uses only a cache it can write), so a
    student's first page does not compile them. The hub runs as root to start them."""

    homes = Unicode(config=True, help="the folder of the students' homes (readable by all, mode 0755)")

    #: every student's system user is in it: what a class log on this machine is shared with
    GROUP = "gearlab_class"            # not gearlab-<a name>: no student's user group

    @property
    def system_user(self) -> str:
        return f"gearlab-{self.user.name}"

    @property
    def home(self) -> Path:
        return Path(self.homes) / self.user.name

    async def start(self):
        if os.geteuid() != 0:
            raise RuntimeError("ClassSpawner runs each student's server as a system user of its own: "
                               "the hub must run as root")
        home = self.home
        try:
            account = pwd.getpwnam(self.system_user)
        except KeyError:
            for command in (["groupadd", "--force", "--system", self.GROUP],
                            ["useradd", "--system", "--user-group", "--groups", self.GROUP, "--home-dir",
                             str(home), "--shell", "/usr/sbin/nologin", "--comment",
                             f"gearlab student {self.user.name}", self.system_user]):
                done = await asyncio.create_subprocess_exec(*command)
                if await done.wait():
                    raise RuntimeError(f"{' '.join(command)} failed (exit {done.returncode})")
            account = pwd.getpwnam(self.system_user)
            self.log.info("system user %s (uid %d) made for %s", self.system_user, account.pw_uid,
                          self.user.name)
        if not home.exists():
            home.mkdir(mode=0o700, parents=True)
            self._seed_numba_cache(home / ".numba")
            for path in [home, *home.rglob("*")]:
                os.chown(path, account.pw_uid, account.pw_gid)
        return await super().start()

    @staticmethod
    def _seed_numba_cache(cache: Path) -> None:
        import gearlab
        source = Path(gearlab.__file__).parent
        hub_cache = os.environ.get("NUMBA_CACHE_DIR")
        seed = Path(hub_cache) / _numba_subpath(source) if hub_cache else source / "__pycache__"
        target = cache / _numba_subpath(source)
        target.mkdir(parents=True)
        for file in seed.glob("*.nb[ci]") if seed.is_dir() else ():
            shutil.copy2(file, target)

    def make_preexec_fn(self, name):
        return set_user_setuid(self.system_user, chdir=False)   # the server goes to its notebook_dir

    def user_env(self, env: dict) -> dict:
        env.update(USER=self.system_user, HOME=str(self.home), SHELL="/usr/sbin/nologin",
                   NUMBA_CACHE_DIR=str(self.home / ".numba"))
        return env


class VoilaOnlyAuthorizer(JupyterHubAuthorizer):
    """A student's server (``--ServerApp.authorizer_class``): JupyterHub's check, then only
    reads, of anything but the files' contents and sessions, and of kernels only the websocket of
    a kernel Voila started for a page (whose messages ``allowed_message_types`` restricts to the
    widgets'). Starting, restarting or interrupting a kernel, sessions, the contents API, nbconvert
    and every write are refused (403), and logged."""

    REFUSED = frozenset({"contents", "sessions", "nbconvert", "terminals"})

    def is_authorized(self, handler, user, action: str, resource: str) -> bool:
        if resource == "kernels":
            allowed = action == "read" or (action == "execute" and isinstance(handler, KernelWebsocketHandler))
        else:
            allowed = action == "read" and resource not in self.REFUSED
        if not allowed:
            self.log.warning("refused: %s %s (%s %s)", action, resource, handler.request.method,
                             handler.request.path)
            return False
        return super().is_authorized(handler, user, action, resource)
