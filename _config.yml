title: "lvlib: re-deriving Kim (2018), launch-vehicle ascent guidance and robust control"
author: lvlib contributors
copyright: "2026"
only_build_toc_files: true
exclude_patterns:
  - .venv/*
  - .venv/**
  - _build/**
  - tests/**
  - lvlib/**
  - scripts/**
  - data/**
  - .ci/**
  - ".pytest_cache/**"
  - "**/.pytest_cache/**"
  - ".ipynb_checkpoints/**"
  - "**/.ipynb_checkpoints/**"
  - README.md
  - _deps/**
  - node_modules/**
execute:
  execute_notebooks: force
  timeout: 600
  allow_errors: false
  stderr_output: remove-warn
bibtex_bibfiles:
  - book/references.bib
sphinx:
  local_extensions:
    offline_pages: book/_ext
  config:
    bibtex_reference_style: author_year
    numfig: true
    math_numfig: true
    suppress_warnings: ["mystnb.unknown_mime_type"]
    html_show_copyright: false
    # MathJax 3 served from the build itself (npm package mathjax@3.2.2, installed by the Makefile into
    # _deps/static/mathjax): the pages render formulas offline.  A relative mathjax_path is taken
    # from the _static directory of the built book.
    html_static_path: ["_deps/static", "book/_static"]
    html_css_files: ["lvlib.css"]
    mathjax_path: "mathjax/tex-chtml.js"
parse:
  myst_enable_extensions:
    - amsmath
    - dollarmath
    - colon_fence
    - deflist
html:
  use_issues_button: false
  use_repository_button: false
