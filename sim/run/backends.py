"""The engines that run a batch: NumPy (:mod:`sim.run.engine`, the default) or the
generated C (:mod:`sim.cengine`, ``--backend c`` in double, ``c-float`` with the law in
the target's float code), and what the C engines support: the package's laws and a law
folder's (``--law-dir``, its own C), on the fixed-step engine; the rig loop (encoders,
estimator, rotor lag, plant rig, voltage limits) on ``c``; the set-point scenario's
command generator on NumPy only."""
from __future__ import annotations

from sim.run import engine

BACKENDS = ("numpy", "c", "c-float")
C_LAWS = ("two-timescale", "printed", "baseline", "dynext", "integral", "integral-aw")


def check(backend: str, law: str, integrator: str, rig_io: tuple[str, ...] = ()) -> None:
    """Raises ValueError (one line naming it) for what ``backend`` does not support;
    ``rig_io`` names the rig-as-firmware-sees-it options in use (sensors, estimator,
    motor lag, plant rig, voltage limits, set-point scenario)."""
    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; choose one of {list(BACKENDS)}")
    if backend == "numpy":
        return
    if law not in C_LAWS:
        raise ValueError(f"--backend {backend} has no law {law!r} (it has {list(C_LAWS)}); "
                         f"use --backend numpy")
    if integrator != "rk4":
        raise ValueError(f"--backend {backend} runs the fixed-step engine: add --integrator rk4")
    if "--scenario setpoint" in rig_io:
        raise ValueError(f"--backend {backend} does not run --scenario setpoint's command "
                         f"generator (use --backend numpy)")
    if backend == "c-float" and rig_io:
        raise ValueError(f"--backend c-float runs the law alone in float: it does not run "
                         f"{', '.join(rig_io)} (use --backend c or numpy)")


def run_batch(backend: str, *args, **kwargs):
    """:func:`sim.run.engine.run_batch` on ``backend`` (same arguments and result; the C
    backends also return ``status`` with ``record``)."""
    if backend == "numpy":
        return engine.run_batch(*args, **kwargs)
    from sim.cengine import engine as cengine

    return cengine.run_batch(*args, backend=backend, **kwargs)
