# pre-commit hooks of fdd: add to a project's .pre-commit-config.yaml as
#   - repo: <this repository>
#     rev: <tag>
#     hooks:
#       - id: fdd-check
# and narrow `files:` to where the project keeps its specs (docs/ci.md).
- id: fdd-check
  name: fdd check (specs, .fis, .fll, .gen, .fsm)
  description: Validate fdd specs, MATLAB .fis, fuzzylite .fll, libFAUDES .gen and UMDES .fsm files by their content.
  entry: fdd check
  language: python
  files: (^|/)specs/.*\.ya?ml$|\.(fis|fll|gen|fsm)$
  require_serial: false
