# physanim: `make run` brings up the studio on a fresh clone, `make test` runs the whole suite.
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
NODE_STAMP := frontend/node_modules/.installed
HOST   ?= 127.0.0.1
PORT   ?= 8000

.PHONY: install run test lint chromium openapi bench clean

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

# Browser tests need Debian's Chromium (never a browser downloaded by a test tool).
chromium:
	@test -x /usr/bin/chromium || (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium)

lint: $(STAMP)
	$(VENV)/bin/ruff check backend tests bench scripts

test: install chromium lint
	$(PY) -m pytest -q

openapi: $(STAMP)
	$(PY) scripts/gen_openapi.py

bench: install
	$(PY) bench/particle_bench.py

clean:
	rm -rf $(VENV) frontend/node_modules var
