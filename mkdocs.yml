site_name: afofc_drake
site_description: Adaptive fuzzy output-feedback control of robot manipulators as Drake block diagrams
repo_name: afofc_drake
docs_dir: docs
strict: true
use_directory_urls: false  # the built site opens from the file system (site/index.html), not only from a server
theme:
  name: material
  features: [navigation.sections, content.code.copy]
hooks:
  - docs/hooks.py
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          options:
            show_source: false
            docstring_style: sphinx
            show_root_heading: true
            heading_level: 3
            show_signature_annotations: true
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
exclude_docs: |
  hooks.py
  results/
nav:
  - Home: index.md
  - The controller as implemented: controller.md
  - The loop and its parts: loop.md
  - Scenario and spec reference: scenario.md
  - Presets and results: presets.md
  - Arms: arms.md
  - Tasks: tasks.md
  - Smooth torque: smooth.md
  - "The cure: postures and tasks no one tuned for": cure.md
  - Sweeps and clusters: sweeps.md
  - Tuning with Optuna: tune.md
  - Generalisation benchmark: bench.md
  - Baselines: baselines.md
  - Sampled-data form: sampled.md
  - On an arm: arm.md
  - On a Franka: franka.md
  - Pages and replays: pages.md
  - Benchmarks: benchmarks.md
  - Caveats: caveats.md
  - Troubleshooting: troubleshooting.md
  - API reference: api.md
