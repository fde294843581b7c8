# The documentation site: `./scripts/docs` builds it into target/site with warnings as errors,
# executing every code block (markdown-exec) and notebook (mkdocs-jupyter) on the way.
site_name: sweptwing
site_description: Nonlinear aeroelastic analysis of swept wings — flutter boundaries and limit-cycle oscillations
repo_url: https://github.com/sweptwing/sweptwing
edit_uri: ""
docs_dir: docs
site_dir: target/site
strict: true
exclude_docs: |
  figures/*.svg
not_in_nav: |
  figures/*

theme:
  name: material
  features:
    - content.code.copy
    - navigation.sections
    - navigation.top
  palette:
    - scheme: default
      toggle: { icon: material/brightness-7, name: Dark mode }
    - scheme: slate
      toggle: { icon: material/brightness-4, name: Light mode }

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc: { permalink: true }
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: [!relative $config_dir]
      check_paths: true
  - pymdownx.details
  - pymdownx.arithmatex: { generic: true }

extra_javascript:
  - javascripts/mathjax.js
  - https://unpkg.com/mathjax@3/es5/tex-mml-chtml.js

plugins:
  - search
  - markdown-exec
  - mkdocs-jupyter:
      execute: true
      allow_errors: false
      include: ["notebooks/*.py"]
      include_source: true
  - mkdocstrings:
      handlers:
        python:
          options:
            docstring_style: numpy
            # The compiled functions and classes state their types in the stub (_core.pyi) and
            # their parameters in numpydoc sections that tests/python/test_docstrings.py checks;
            # griffe reads neither for a compiled module's classes.
            docstring_options:
              warn_unknown_params: false
              warn_missing_types: false
            allow_inspection: true
            show_source: false
            show_root_heading: true
            members_order: source
            heading_level: 2

nav:
  - Home: index.md
  - Getting started:
      - The two commands: guide/index.md
      - Flutter and V-g: guide/flutter.md
      - A limit cycle: guide/lco.md
      - A branch with stability: guide/branch.md
      - A bifurcation diagram: guide/bifurcation.md
      - The sweep atlas: guide/atlas.md
      - Freeplay: guide/freeplay.md
      - A dimensional wing: guide/dimensional.md
  - Notebooks:
      - The paper in ten minutes: notebooks/paper_in_ten_minutes.py
      - A freeplay study: notebooks/freeplay_study.py
  - Reference:
      - Case files: reference/case-file.md
      - Command line: reference/cli.md
      - Python API: reference/python.md
      - Rust API: reference/rust.md
  - Theory:
      - The equations: theory.md
      - The specification: MODEL.md
  - Validation: validation.md
  - Limitations: limitations.md
