"""Benchmarks of the generated controller against hand-written references (`make bench`).

Modules:
    cbuild: builds bench/driver.c, the generated C files and tests/reference/ref_controller.c.
    callgrind: instructions per call of one C function under valgrind's callgrind.
    pytime: wall-clock medians of generated.controller vs tests.reference.ref_numpy.
    report: the Markdown tables written to bench/results.md.

See docs/benchmarks.md for the method and the figures.
"""
