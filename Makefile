# Entry points for a fresh machine (Python 3.11 + make; npm and apt-get for the browser check):
#   make book          install into .venv if needed, execute every chapter, render _build/html
#   make test          install into .venv if needed, ruff, unit tests, nbval over every chapter
#   make test-portable nbval again under every other OpenBLAS kernel and NumPy dispatch level the CPU has, and with
#                      perturbed solver starts (outputs must not depend on the CPU)
#   make data          regenerate the stale data files under data/, upstream first (long; progress bar)
#   make execute       re-execute every chapter in place (after changing lvlib or data/; commit the outputs)
#   make html          render the committed chapter outputs (no execution; what CI checks)
#   make check-html    open every rendered page in headless Chromium, offline, and check it
#   make check-install pip install . into an empty virtual environment and run the README's campaign example
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
MATHJAX := _deps/static/mathjax/tex-chtml.js
MATHJAX_VERSION := 3.2.2
export PYDEVD_DISABLE_FILE_VALIDATION := 1
# threaded OpenBLAS made SLICOT SB10AD ~30x slower on this 2-core machine
export OPENBLAS_NUM_THREADS := 1
# the chapters are the notebooks listed in _toc.yml (drafts not yet in the book are not tested)
CHAPTERS := $(addsuffix .ipynb,$(filter-out book/glossary,$(shell grep -o 'book/[A-Za-z0-9_]*' _toc.yml)))
NBVAL := $(PY) -m pytest --nbval $(CHAPTERS) --nbval-sanitize-with book/sanitize.cfg -p no:cacheprovider

.PHONY: book html test unit lint nbval test-portable data execute check-html check-install install clean

install: $(STAMP)

$(STAMP): requirements.txt pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.txt
	$(PY) -m pip install --quiet --no-deps --no-build-isolation -e .
	touch $(STAMP)

$(MATHJAX):
	npm install --silent --no-audit --no-fund --prefix _deps mathjax@$(MATHJAX_VERSION)
	mkdir -p _deps/static
	rm -rf _deps/static/mathjax
	cp -r _deps/node_modules/mathjax/es5 _deps/static/mathjax

book: $(STAMP) $(MATHJAX)
	$(VENV)/bin/jupyter-book build . -W -n --keep-going
	@echo "Book written to _build/html/index.html"

html: $(STAMP) $(MATHJAX)
	mkdir -p _build
	sed 's/execute_notebooks: force/execute_notebooks: "off"/' _config.yml > .config_render.yml
	$(VENV)/bin/jupyter-book build . --config $(CURDIR)/.config_render.yml -W -n --keep-going
	@echo "Book rendered (committed outputs) to _build/html/index.html"

lint: $(STAMP)
	$(VENV)/bin/ruff check lvlib tests scripts

unit: $(STAMP)
	$(PY) -m pytest tests --ignore=tests/html -p no:cacheprovider

nbval: $(STAMP)
	$(NBVAL)

test: $(STAMP)
	$(VENV)/bin/ruff check lvlib tests scripts
	$(PY) -m pytest tests --ignore=tests/html -p no:cacheprovider
	$(NBVAL)

test-portable: $(STAMP)
	$(PY) tests/portable/harness.py

check-install:
	$(PYTHON) tests/install/check_install.py

data: $(STAMP)
	$(PY) scripts/make_data.py

execute: $(STAMP)
	$(VENV)/bin/jupyter execute --inplace --timeout=-1 $(CHAPTERS)

check-html: $(STAMP)
	@command -v chromium >/dev/null 2>&1 || (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium)
	@test -f _build/html/index.html || $(MAKE) html
	$(PY) -m pytest tests/html -p no:cacheprovider -q

clean:
	rm -rf _build
