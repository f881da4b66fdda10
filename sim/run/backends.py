"""The engines that run a batch: NumPy (:mod:`sim.run.engine`, the default) or the
generated C (:mod:`sim.cengine`, ``--backend c`` in double, ``c-float`` with the law in
the target's float code), and what the C engines support."""
from __future__ import annotations

from sim.run import engine

BACKENDS = ("numpy", "c", "c-float")
C_LAWS = ("two-timescale", "printed", "baseline", "dynext", "integral", "integral-aw")


def check(backend: str, law: str, law_dir: str | None, integrator: str,
          rig_io: tuple[str, ...] = ()) -> None:
    """Raises ValueError (one line naming it) for what ``backend`` does not support;
    ``rig_io`` names the rig-as-firmware-sees-it options in use (sensors, estimator,
    motor lag, voltage limits, set-point scenario), which only the NumPy engine runs."""
    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; choose one of {list(BACKENDS)}")
    if backend == "numpy":
        return
    if law_dir is not None:
        raise ValueError(f"--backend {backend} runs the generated C of the package: "
                         f"--law-dir is not supported (use --backend numpy)")
    if law not in C_LAWS:
        raise ValueError(f"--backend {backend} has no law {law!r} (it has {list(C_LAWS)}); "
                         f"use --backend numpy")
    if integrator != "rk4":
        raise ValueError(f"--backend {backend} runs the fixed-step engine: add --integrator rk4")
    if rig_io:
        raise ValueError(f"--backend {backend} does not run {', '.join(rig_io)} "
                         "(use --backend numpy)")


def run_batch(backend: str, *args, **kwargs):
    """:func:`sim.run.engine.run_batch` on ``backend`` (same arguments and result; the C
    backends also return ``status`` with ``record``)."""
    if backend == "numpy":
        return engine.run_batch(*args, **kwargs)
    from sim.cengine import engine as cengine

    return cengine.run_batch(*args, backend=backend, **kwargs)
