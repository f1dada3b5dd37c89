# Jupyter Book (v1) configuration. The book root is the repository root.
title: "pviaduct-lite: vehicles on a periodic viaduct under seismic waves"
author: "pviaduct-lite developers"
copyright: "2026"
only_build_toc_files: true
exclude_patterns:
  - .venv
  - _build
  - tests
  - README.md
  - .pytest_cache
  - "**/.ipynb_checkpoints"
  - papermill_runs
  - bench_output
  - .ci
  - data
  - pviaduct_lite
  - "*.egg-info"
  - .jupyter_cache

execute:
  execute_notebooks: cache   # re-executes only notebooks whose code changed
  timeout: 1200              # seconds per cell
  allow_errors: false        # a failing cell fails the build
  stderr_output: show

parse:
  myst_enable_extensions:
    - amsmath
    - colon_fence
    - deflist
    - dollarmath
    - substitution

bibtex_bibfiles:
  - book/references.bib

# No launch/repository buttons: the book must build and read offline.
launch_buttons:
  notebook_interface: classic
  binderhub_url: ""
  jupyterhub_url: ""
  colab_url: ""
  deepnote_url: ""
  thebe: false

html:
  use_edit_page_button: false
  use_repository_button: false
  use_issues_button: false
  use_multitoc_numbering: true
  home_page_in_navbar: true

sphinx:
  extra_extensions:
    - sphinx-mathjax-offline            # copies MathJax 3 into _static: no CDN
  local_extensions:
    unique_scripts: book/_ext           # one copy of each <script> per page
  config:
    nb_execution_raise_on_error: true   # notebook errors are build errors
    nb_merge_streams: true
    mathjax_path: mathjax/tex-chtml.js
    numfig: true                        # numbered figures and equations
    math_numfig: true
