site_name: airshipsim
site_description: Robotic-airship simulation and the unified backstepping sliding mode framework
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features: [navigation.sections, content.code.copy]
markdown_extensions:
  - tables
  - toc:
      permalink: true
  - admonition
  - pymdownx.superfences
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            members_order: source
nav:
  - Home: index.md
  - The model and its conventions: model.md
  - Physics reference: physics.md
  - The control framework: control.md
  - Architecture: architecture.md
  - Results: results.md
  - Scenario keys: scenarios.md
  - Sweeps and Monte Carlo studies: sweeps.md
  - Tuning a controller: tuning.md
  - Benchmarks: benchmarks.md
  - The paper's claims: claims.md
  - Tutorials:
      - Design your own controller: tutorials/own-controller.md
      - The framework on another system: tutorials/another-system.md
      - A robustness study on a cluster: tutorials/cluster.md
      - A reinforcement-learning agent: tutorials/rl-agent.md
  - API: api.md
