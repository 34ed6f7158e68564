# Two entry points for a fresh machine (Python 3.11 + make):
#   make book   install into .venv if needed, execute every chapter, render _build/html
#   make test   install into .venv if needed, unit tests + nbval over every chapter
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
export PYDEVD_DISABLE_FILE_VALIDATION := 1
# threaded OpenBLAS made SLICOT SB10AD ~30x slower on this 2-core machine
export OPENBLAS_NUM_THREADS := 1
# the chapters are the notebooks listed in _toc.yml (drafts not yet in the book are not tested)
CHAPTERS := $(addsuffix .ipynb,$(filter-out book/index,$(shell grep -o 'book/[A-Za-z0-9_]*' _toc.yml)))

.PHONY: book test unit nbval install clean

install: $(STAMP)

$(STAMP): requirements.txt pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.txt
	$(PY) -m pip install --quiet --no-deps --no-build-isolation -e .
	touch $(STAMP)

book: $(STAMP)
	$(VENV)/bin/jupyter-book build . -W -n --keep-going
	@echo "Book written to _build/html/index.html"

unit: $(STAMP)
	$(PY) -m pytest tests -p no:cacheprovider

nbval: $(STAMP)
	$(PY) -m pytest --nbval $(CHAPTERS) --nbval-sanitize-with book/sanitize.cfg -p no:cacheprovider

test: $(STAMP)
	$(PY) -m pytest tests -p no:cacheprovider
	$(PY) -m pytest --nbval $(CHAPTERS) --nbval-sanitize-with book/sanitize.cfg -p no:cacheprovider

clean:
	rm -rf _build
