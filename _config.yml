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
    - sphinx.ext.autodoc                # the API reference page (book/api.md)
    - sphinx.ext.napoleon               # numpydoc sections of the docstrings
  local_extensions:
    unique_scripts: book/_ext           # one copy of each <script> per page
    plain_docstrings: book/_ext         # |x| in docstrings is an absolute value
  config:
    nb_execution_raise_on_error: true   # notebook errors are build errors
    nb_merge_streams: true
    mathjax_path: mathjax/tex-chtml.js
    bibtex_default_style: plain         # numbered citations ([1]); the paper has no author for an alpha label
    numfig: true                        # numbered figures and equations
    math_numfig: true
    numfig_secnum_depth: 1              # figures numbered per chapter: Fig. 7.2
    autodoc_member_order: bysource
    autodoc_typehints: signature
    autodoc_default_options:
      undoc-members: false
    napoleon_google_docstring: false
    napoleon_use_param: false           # types as text (no cross-reference per type)
    napoleon_use_rtype: false
    napoleon_use_ivar: true             # dataclass attributes once, in the class
    add_module_names: false
    # type hints of numpy/scipy classes have no target in an offline build
    nitpick_ignore_regex:
      - [py:class, ".*"]
      - [py:obj, "numpy.*"]
