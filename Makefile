# physanim: `make run` brings up the studio on a fresh clone, `make test` runs the whole suite.
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
NODE_STAMP := frontend/node_modules/.installed
HOST   ?= 127.0.0.1
PORT   ?= 8000

.PHONY: install run test lint system-deps openapi bench clean

$(PY):
	python3 -m venv $(VENV)

$(STAMP): pyproject.toml | $(PY)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[dev]'
	touch $@

$(NODE_STAMP): frontend/package.json frontend/package-lock.json
	cd frontend && npm ci --no-audit --no-fund
	touch $@

install: $(STAMP) $(NODE_STAMP)

run: install
	$(VENV)/bin/physanim serve --host $(HOST) --port $(PORT)

# What the tests need from Debian: Chromium for the browser tests (never a browser downloaded by
# a test tool), redis-server for the throwaway Redis of the rq engine's tests, docker-compose to
# check docker-compose.yml against the Compose specification.
SYSTEM_TOOLS := /usr/bin/chromium:chromium /usr/bin/redis-server:redis-server /usr/bin/docker-compose:docker-compose
system-deps:
	@missing=""; for pair in $(SYSTEM_TOOLS); do test -x "$${pair%%:*}" || missing="$$missing $${pair##*:}"; done; \
	if [ -n "$$missing" ]; then apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; fi

lint: $(STAMP)
	$(VENV)/bin/ruff check backend tests bench scripts

# Files on two processes (--dist loadfile keeps a file's module fixtures, its servers and searches, in
# one process); TEST_PROCESSES=1 runs them one after another.
TEST_PROCESSES ?= 2
test: install system-deps lint
	$(PY) -m pytest -q -n $(TEST_PROCESSES) --dist loadfile

openapi: $(STAMP)
	$(PY) scripts/gen_openapi.py

bench: install
	for b in bench/*_bench.py; do $(PY) $$b || exit 1; done

clean:
	rm -rf $(VENV) frontend/node_modules var
