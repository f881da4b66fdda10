"""Benchmarks of the generated controller against hand-written references (`make bench`).

Modules:
    cbuild: builds studies/bench/driver.c, the generated C files and studies/reference/ref_controller.c.
    callgrind: instructions per call of one C function under valgrind's callgrind.
    pytime: wall-clock medians of generated.controller vs studies.reference.ref_numpy.
    report: the Markdown tables of the measurements (plain JSON).
    page: docs/bench-results.md, rendered from docs/bench-results.results.json.
    sweep: wall time of a batched sweep and its profile.

See docs/benchmarks.md for the method and the figures.
"""
