site_name: pochhammer
site_description: Guided longitudinal waves in elastic rods — Pochhammer–Chree tracer, DEM chain, signals
docs_dir: docs
strict: true
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Theory: theory.md
  - Numerical method: method.md
  - The DEM chain: dem.md
  - The study reproduced: study.md
  - What accuracy costs: benchmarks.md
  - Examples: examples.md
  - API reference: api.md
markdown_extensions:
  - tables
  - toc:
      permalink: true
  - pymdownx.snippets:
      base_path: [docs/examples]
      check_paths: true
  - pymdownx.superfences
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            members_order: source
            merge_init_into_class: true
