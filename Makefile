# Two commands matter: `make app` and `make test`. Both create .venv when it is missing.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

PORT   ?= 8866
# make serve: which app, and the address to bind (0.0.0.0 to let a classroom reach it)
APP    ?= explorer
HOST   ?= 127.0.0.1
# preheated kernels (apps/voila.py: 8): set POOL to the class size
POOL   ?=
CHROMIUM := /usr/bin/chromium
# the class log's PostgreSQL, for its tests (Debian's; SQLite needs nothing)
POSTGRES := /usr/lib/postgresql
# a class log (SQLite file or postgresql:// URL): make serve/lessons record answers to it, make class shows them
CLASS_LOG ?=
CLASS_PORT ?= 8867
# make hub: JupyterHub with configurable-http-proxy (npm, on Debian's nodejs) installed into .hub/
HUB_PASSWORD ?=
# the instructor's own password (the hub's admin): never the class's
HUB_ADMIN_PASSWORD ?=
CHP := .hub/node_modules/.bin/configurable-http-proxy
# every server's settings are gearlab.serving.settings' table: a personal server's as flags (loopback, no
# tracebacks, 8 kernels at most, kernels of closed pages culled after 2 idle minutes, the repolling kernel
# client, each page's messages metered); make serve's from apps/voila.py
SETTINGS = $(abspath $(PY)) -m gearlab.serving.settings --flags

LAB    := $(VENV)/.lab
# the servers run in apps/ and lessons/, so a relative SQLite path is made absolute (a URL is kept)
LOGGING := $(if $(CLASS_LOG),GEARLAB_CLASS_LOG=$(if $(findstring ://,$(CLASS_LOG)),$(CLASS_LOG),$(abspath $(CLASS_LOG))))

.PHONY: app noise serve lessons class hub lab demo test test-all properties-long bench load-test clean

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[all,test]'
	$(PY) -c "import gearlab; gearlab.warmup()"
	touch $(STAMP)

# the browser tests drive Debian's Chromium (Playwright cannot download its own here)
$(CHROMIUM):
	apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium

$(POSTGRES):
	apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq postgresql

$(CHP):
	command -v npm >/dev/null || { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq nodejs npm; }
	npm install --silent --no-audit --no-fund --prefix .hub configurable-http-proxy@5

app: $(STAMP)
	@echo "gearlab explorer: open http://127.0.0.1:$(PORT)/ (Ctrl-C stops it)"
	$(VENV)/bin/voila apps/explorer.ipynb --port=$(PORT) $$($(SETTINGS) app)

noise: $(STAMP)
	@echo "gearlab noise dashboard: open http://127.0.0.1:$(PORT)/ (Ctrl-C stops it)"
	$(VENV)/bin/voila apps/noise.ipynb --port=$(PORT) $$($(SETTINGS) app)

# one server for a class: apps/voila.py preheats a pool of kernels, culls abandoned ones,
# hides tracebacks and sources (see docs/classroom.md for sizing and JupyterHub)
serve: $(STAMP)
	@case "$(HOST)" in 127.0.0.1|localhost|::1) ;; *) \
	  echo "******************************************************************************"; \
	  echo "* WARNING: serving on $(HOST) with NO LOGIN and NO TLS: anyone who can reach  "; \
	  echo "* this address can open pages, start kernels and read what is sent in clear.  "; \
	  echo "* For a class, use make hub (logins) behind HTTPS: docs/classroom.md.         "; \
	  echo "******************************************************************************";; esac
	@echo "gearlab $(APP) for a class: http://$(HOST):$(PORT)/ (Ctrl-C stops it)"
	cd apps && $(LOGGING) ../$(VENV)/bin/voila $(APP).ipynb --port=$(PORT) --Voila.ip=$(HOST) $(if $(POOL),--pool_size=$(POOL))

lessons: $(STAMP)
	@echo "gearlab lessons: open http://127.0.0.1:$(PORT)/voila/render/00_index.ipynb (Ctrl-C stops it)"
	cd lessons && $(LOGGING) ../$(VENV)/bin/voila --port=$(PORT) $$($(SETTINGS) app)

# the instructor's live view of CLASS_LOG, on its own port: serve it to the instructor only
class: $(STAMP)
	@test -n "$(CLASS_LOG)" || { echo "make class needs CLASS_LOG=<SQLite file or postgresql:// URL>, the log make serve/lessons write"; exit 2; }
	@echo "gearlab class view of $(CLASS_LOG): open http://127.0.0.1:$(CLASS_PORT)/ (Ctrl-C stops it)"
	GEARLAB_CLASS_LOG=$(CLASS_LOG) $(VENV)/bin/voila apps/class.ipynb --port=$(CLASS_PORT) $$($(SETTINGS) app)

# JupyterHub on this machine (deploy/jupyterhub_config.py): students log in at http://127.0.0.1:8000/
# with any name and HUB_PASSWORD, the instructor with HUB_ADMIN_PASSWORD; each student's server runs as
# a system user of its own (gearlab-<name>), which takes root
hub: $(STAMP) $(CHP)
	@test -n "$(HUB_PASSWORD)" || { echo "make hub needs HUB_PASSWORD=<the class's shared password> (or see docs/classroom.md for LTI)"; exit 2; }
	@test -n "$(HUB_ADMIN_PASSWORD)" || echo "make hub: no HUB_ADMIN_PASSWORD=<the instructor's own password>: no one logs in as the instructor"
	@test "$$(id -u)" = 0 || { echo "make hub runs each student's server as a system user of its own: run it as root"; exit 2; }
	@echo "gearlab hub: open http://127.0.0.1:8000/ (Ctrl-C stops it)"
	$(LOGGING) GEARLAB_HUB_PASSWORD=$(HUB_PASSWORD) GEARLAB_HUB_ADMIN_PASSWORD=$(HUB_ADMIN_PASSWORD) $(VENV)/bin/jupyterhub -f deploy/jupyterhub_config.py

# the lessons in JupyterLab (JupyterLab is installed for this target only: the [lab] extra)
$(LAB): $(STAMP)
	$(PY) -m pip install --quiet -e '.[all,lab]'
	touch $(LAB)

lab: $(LAB)
	@echo "gearlab lessons in JupyterLab: open the URL below (Ctrl-C stops it)"
	$(VENV)/bin/jupyter lab --no-browser --ServerApp.ip=127.0.0.1 --port=$(PORT) lessons/00_index.ipynb

demo: $(STAMP)
	$(PY) -m gearlab.demo

# CI (CI=true) runs every test, the slow ones too; on a workstation make test leaves those to test-all
test: $(STAMP) $(CHROMIUM) $(POSTGRES) $(CHP)
	$(PY) -m pytest $(if $(filter true 1,$(CI)),-m '')

test-all: $(STAMP) $(CHROMIUM) $(POSTGRES) $(CHP)
	$(PY) -m pytest -m ''

# the property-based suite with 500 examples per test instead of 30 (about half a minute)
properties-long: $(STAMP)
	$(PY) benchmarks/properties_long.py

load-test: $(STAMP)
	$(PY) benchmarks/load_test.py

bench: $(STAMP) $(CHROMIUM)
	$(PY) benchmarks/bench_kernel.py
	$(PY) benchmarks/bench_core.py
	$(PY) benchmarks/bench_random.py
	$(PY) benchmarks/bench_dashboard.py
	$(PY) benchmarks/bench_animation.py
	$(PY) benchmarks/bench_sweep.py

clean:
	rm -rf $(VENV) build *.egg-info
