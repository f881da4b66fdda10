"""Studies that measure the product and write the pages of docs/ (not installed).

Each is a ``python -m`` entry that writes one page (the Makefile's targets run them):
``studies.figures`` (docs/figures/), ``studies.robustness`` (docs/robustness.md),
``studies.comparison`` (docs/comparison.md), ``studies.rig_docs`` (docs/quanser_rig.md),
``studies.bench`` (studies/bench/results.md, the figures of docs/benchmarks.md).
``studies.reference`` holds the hand-written references that tests and studies
check the generated code against; nothing in the product imports this package.
"""
