"""JupyterHub for a gearlab class: each student logs in and gets a server of their own that serves
the dashboards and the lessons through Voila (``/user/<name>/voila/render/apps/explorer.ipynb``,
``…/lessons/00_index.ipynb``), culled when idle. ``make hub`` runs it on this machine with the
local spawner and configurable-http-proxy; ``docs/classroom.md`` says how to run it for a class.

Everything a site changes is an environment variable (``make hub`` sets them from its own):

==========================  ==========================================================  ==============
variable                    what                                                        default
==========================  ==========================================================  ==============
GEARLAB_HUB_IP, _PORT       where students connect                                      127.0.0.1 8000
GEARLAB_HUB_STATE           the hub's database and cookie secret (mode 0700)            ../.hub/state
GEARLAB_HUB_HOMES           the students' homes, each of a system user of its own       ../.hub/homes
GEARLAB_HUB_AUTH            ``shared-password`` (a test or workshop: any name, one      shared-password
                            password) or ``lti13`` (a course platform: Moodle, Canvas…)
GEARLAB_HUB_PASSWORD        the students' shared password (``shared-password``)
GEARLAB_HUB_ADMIN           the instructor's user name: admin, may open the class view  instructor
GEARLAB_HUB_ADMIN_PASSWORD  the instructor's own password (``shared-password``; the     (none: no
                            class's never logs the instructor in)                       admin login)
GEARLAB_HUB_PYTHON          the Python the students' servers run (their system users      the hub's
                            must be able to run it and read its packages)
GEARLAB_HUB_IDLE            a student's server idle this long is stopped, s             1800
GEARLAB_CLASS_LOG           the class log every student's kernels write to              (none)
GEARLAB_VARIANTS            each student's own numbers, seeded by their user name       off
                            (``on``/``off``: gearlab.variants)
GEARLAB_VARIANT_SALT        the course's salt for the variants                          (none)
GEARLAB_COURSE              the course file (TOML: variants on, salt, fixed variants)   (none)
==========================  ==========================================================  ==============
"""

import os
import pathlib
import shutil
import sys

from gearlab.hubauth import ClassAuthenticator, normalize
from gearlab.serving.settings import flags, kernel_env
from gearlab.variants import COURSE_ENVIRONMENT, ENABLE_ENVIRONMENT, SALT_ENVIRONMENT

ROOT = pathlib.Path(__file__).resolve().parents[1]
env = os.environ.get
STATE = pathlib.Path(env("GEARLAB_HUB_STATE", ROOT / ".hub" / "state")).resolve()
STATE.mkdir(parents=True, exist_ok=True)
STATE.chmod(0o700)              # the database and the cookie secret: the hub's alone
HOMES = pathlib.Path(env("GEARLAB_HUB_HOMES", ROOT / ".hub" / "homes")).resolve()
BIN = pathlib.Path(sys.executable).parent
c = get_config()  # noqa: F821 (JupyterHub's config loader defines it)

# --- where it listens, and its state -------------------------------------------------------------
c.JupyterHub.ip = env("GEARLAB_HUB_IP", "127.0.0.1")
c.JupyterHub.port = int(env("GEARLAB_HUB_PORT", "8000"))
c.JupyterHub.hub_port = int(env("GEARLAB_HUB_API_PORT", "8081"))
c.JupyterHub.db_url = f"sqlite:///{STATE / 'jupyterhub.sqlite'}"
c.JupyterHub.cookie_secret_file = str(STATE / "jupyterhub_cookie_secret")
c.ConfigurableHTTPProxy.pid_file = str(STATE / "proxy.pid")
c.ConfigurableHTTPProxy.api_url = f"http://127.0.0.1:{env('GEARLAB_HUB_PROXY_API_PORT', '8001')}"
proxy = ROOT / ".hub" / "node_modules" / ".bin" / "configurable-http-proxy"
c.ConfigurableHTTPProxy.command = [str(proxy) if proxy.exists() else shutil.which("configurable-http-proxy")
                                   or "configurable-http-proxy"]

# --- who may log in --------------------------------------------------------------------------------
admin = normalize(env("GEARLAB_HUB_ADMIN", "instructor"))
c.Authenticator.admin_users = {admin}
auth = env("GEARLAB_HUB_AUTH", "shared-password")
if auth == "shared-password":
    if not env("GEARLAB_HUB_PASSWORD"):
        sys.exit("GEARLAB_HUB_PASSWORD is not set: the shared-password login needs one "
                 "(make hub HUB_PASSWORD=…), or set GEARLAB_HUB_AUTH=lti13 for a course platform")
    if env("GEARLAB_HUB_ADMIN_PASSWORD") == env("GEARLAB_HUB_PASSWORD"):
        sys.exit("GEARLAB_HUB_ADMIN_PASSWORD is the class's password: the instructor's must be their own")
    # students: any name and the class password; the instructor: their own; throttled (gearlab.hubauth)
    c.JupyterHub.authenticator_class = ClassAuthenticator
    c.ClassAuthenticator.class_password = env("GEARLAB_HUB_PASSWORD")
    c.ClassAuthenticator.admin_password = env("GEARLAB_HUB_ADMIN_PASSWORD", "")
    c.Authenticator.allow_all = True
elif auth == "lti13":
    # pip install jupyterhub-ltiauthenticator; the platform's values come from its LTI tool registration
    c.JupyterHub.authenticator_class = "ltiauthenticator.lti13.auth.LTI13Authenticator"
    c.LTI13Authenticator.issuer = env("GEARLAB_LTI_ISSUER")
    c.LTI13Authenticator.client_id = [env("GEARLAB_LTI_CLIENT_ID")]
    c.LTI13Authenticator.authorize_url = env("GEARLAB_LTI_AUTHORIZE_URL")
    c.LTI13Authenticator.jwks_endpoint = env("GEARLAB_LTI_JWKS_URL")
    c.LTI13Authenticator.username_key = "sub"          # the platform's opaque id: pseudonymous
    c.Authenticator.allow_all = True
else:
    sys.exit(f"GEARLAB_HUB_AUTH = {auth!r}: it is one of shared-password, lti13")

# logging out stops the student's server and ends every session of theirs (gearlab.hubauth); a
# login lasts a class day
c.JupyterHub.shutdown_on_logout = True
c.JupyterHub.cookie_max_age_days = 1

# --- each student's server: the dashboards and lessons through Voila -------------------------------
# Each student's server runs as a system user of its own (gearlab-<name>, made on the first login,
# as The Littlest JupyterHub does), with a home of its own; on a cluster, KubeSpawner
# (deploy/z2jh-values.yaml) runs each in a container of its own as uid 1000.
c.JupyterHub.spawner_class = "gearlab.hubauth.ClassSpawner"
HOMES.mkdir(parents=True, exist_ok=True)
HOMES.chmod(0o755)
c.ClassSpawner.homes = str(HOMES)
# the Python the students' servers run: every student's system user must be able to run it and read
# its packages (the hub's own, unless it lives where they cannot reach, e.g. under /root)
c.Spawner.cmd = [env("GEARLAB_HUB_PYTHON", sys.executable), "-m", "jupyterhub.singleuser"]
c.Spawner.notebook_dir = str(ROOT)
c.Spawner.default_url = "/voila/render/lessons/00_index.ipynb"
# what every student's server runs with, from the one table of gearlab's servers
# (gearlab.serving.settings: Voila only, tracebacks and sources hidden, three kernels at most,
# closed pages' kernels culled, each page's messages metered, the files read-only)
c.Spawner.args = list(flags("hub"))
# (NUMBA_CACHE_DIR: ClassSpawner gives each student's its own)
# (the class log and the course's variants: the hub's own settings of them passed on)
COURSE = ("GEARLAB_CLASS_LOG", ENABLE_ENVIRONMENT, SALT_ENVIRONMENT, COURSE_ENVIRONMENT)
c.Spawner.environment = {**kernel_env("hub"), **{k: env(k) for k in COURSE if env(k)}}
# per student (docs/classroom.md: the server and one page ~450 MB, each further page ~170 MB, so
# the three pages of max_kernels ~800 MB; one run of the default dashboard ~60 ms of a core). The
# local spawner passes them on as MEM_LIMIT/CPU_LIMIT; spawners that run containers (KubeSpawner,
# DockerSpawner, SystemdSpawner) enforce them.
c.Spawner.mem_limit = "1G"
c.Spawner.cpu_limit = 1.0
c.Spawner.start_timeout = 120
# a link to a page of a server that is not running (never started, or culled) starts it
c.JupyterHub.implicit_spawn_seconds = 1
c.Spawner.http_timeout = 90

# --- stop idle servers ----------------------------------------------------------------------------
idle = int(env("GEARLAB_HUB_IDLE", "1800"))
c.JupyterHub.services = [{
    "name": "idle-culler",
    "command": [str(BIN / "jupyterhub-idle-culler"), f"--timeout={idle}",
                f"--cull-every={max(1, min(idle // 4, 300))}"],
}]
c.JupyterHub.load_roles = [{
    "name": "idle-culler",
    "scopes": ["list:users", "read:users:activity", "read:servers", "delete:servers"],
    "services": ["idle-culler"],
}]
# activity is what the culler goes by: report it often enough for the idle time chosen
c.JupyterHub.last_activity_interval = max(1, min(idle // 4, 300))
c.Spawner.environment["JUPYTERHUB_ACTIVITY_INTERVAL"] = str(max(1, min(idle // 4, 300)))
