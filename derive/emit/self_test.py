"""Golden test vectors of the float C functions and the self-test that replays them on a target.

Each function gets a nominal vector (status 0), one vector per status bit it can return
that a search of its input space finds (each guard, an invalid parameter, a clamp), and
a NaN input (``E_NONFINITE``). Inputs are float values; the status and the outputs are
those of the emitted Python module (double, the same statements as the C) on exactly
those inputs. A vector is kept only if it is robust: inputs moved by a few parts in 10^5
give the same status and outputs within a tenth of the self-test's tolerance, so that a
correct float build on any compiler and libm passes it and a wrong one does not.
"""
from __future__ import annotations

import types
from dataclasses import dataclass

import numpy as np

from derive.emit.config import c_configs
from derive.emit.param_check import c_kernel_spec
from derive.emit.render import render_template
from derive.emit.spec import FunctionSpec

#: The self-test's tolerance: |out - golden| <= TOL (1 + |golden|) for every output.
TOL = 2e-3
SAMPLES = 4000
#: The share of negative parameter entries in each pass of the search.
PASSES = (0.08, 0.3, 0.02, 0.15)
PARAM_ARGS = ("p", "q", "physical")


@dataclass(frozen=True)
class Vector:
    """One call: the function, its inputs (float values), the status and the outputs."""

    fn: str
    inputs: tuple[tuple[float, ...], ...]
    status: int
    outputs: tuple[float, ...]
    what: str


def module(text: str) -> types.ModuleType:
    """The emitted Python module's text as a module (not imported, not written)."""
    mod = types.ModuleType("heli3dof_self_test_golden")
    exec(compile(text, "<generated module>", "exec"), mod.__dict__)  # noqa: S102
    return mod


def _draw(rng: np.random.Generator, name: str, size: int, n: int, negative: float) -> np.ndarray:
    """``n`` random float-valued rows of an input: parameters positive but for a share
    ``negative`` (and a few exact zeros) and spread over decades, states mostly small with
    some large entries and some near a right angle."""
    if name in PARAM_ARGS:
        a = 10.0 ** rng.uniform(-3.0, 0.7, (n, size))
        a = np.where(rng.random((n, size)) < negative, -a, a)
        a = np.where(rng.random((n, size)) < 0.02, 0.0, a)          # an exact zero
    else:
        a = rng.uniform(-1.0, 1.0, (n, size))
        a = np.where(rng.random((n, size)) < 0.25, rng.uniform(-4.0, 4.0, (n, size)), a)
        a = np.where(rng.random((n, size)) < 0.05, rng.uniform(-60.0, 60.0, (n, size)), a)
        right = np.sign(rng.uniform(-1.0, 1.0, (n, size))) * (np.pi / 2 + rng.uniform(-0.005, 0.005, (n, size)))
        a = np.where(rng.random((n, size)) < 0.03, right, a)       # near a right angle
    return a.astype(np.float32).astype(float)


def _value(mod, name: str, row: list[np.ndarray], status: int, no_command: int,
           n: int) -> np.ndarray | None:
    """The C outputs: 0 where the status leaves no command, else the function's result
    (None where the module refuses what C computes: a parameter outside the range rule,
    which C leaves to params_check)."""
    if status & no_command:
        return np.zeros(n)
    try:
        with np.errstate(all="ignore"):
            out = getattr(mod, name)(*row)
        parts = out if isinstance(out, tuple) else (out,)   # outputs of different sizes
        return np.concatenate([np.asarray(o, dtype=float).ravel() for o in parts])
    except ValueError:
        return None


def _robust(mod, spec, row, status, out, no_command, rng) -> bool:
    """The same status and nearly the same outputs for inputs moved by ~3e-5."""
    name, n = spec.name, len(spec.result)
    for _ in range(3):
        moved = [a * (1.0 + 3e-5 * rng.standard_normal(a.shape)) for a in row]
        st = int(getattr(mod, name + "_status")(*moved))
        val = _value(mod, name, moved, st, no_command, n)
        if st != status or val is None or np.any(np.abs(val - out) > 0.1 * TOL * (1 + np.abs(out))):
            return False
    return bool(np.all(np.isfinite(out)))


def vectors(specs: list[FunctionSpec], mod, status: dict[str, int], seed: int = 1) -> list[Vector]:
    """The vectors of every function of ``specs`` (those ``mod`` holds)."""
    no_command = status["E_NULL"] | status["E_NONFINITE"] | status["E_PARAM"] | status["E_OVERFLOW"]
    names = {v: k for k, v in status.items()}
    out: list[Vector] = []
    for spec in specs:
        rng = np.random.default_rng(seed)
        sizes = [(a, len(s)) for a, s in spec.inputs]
        wanted = [0, *c_kernel_spec(spec)[0].status_bits]
        for negative in PASSES:                    # until every wanted status has a vector
            rows = [_draw(rng, a, k, SAMPLES, negative) for a, k in sizes]
            with np.errstate(all="ignore"):
                st = np.asarray(getattr(mod, spec.name + "_status")(*rows))
            for bit in list(wanted):
                hits = np.flatnonzero(st == 0) if bit == 0 else np.flatnonzero(st & bit)
                for i in hits[:40]:
                    row = [r[i] for r in rows]
                    val = _value(mod, spec.name, row, int(st[i]), no_command, len(spec.result))
                    if val is not None and _robust(mod, spec, row, int(st[i]), val, no_command, rng):
                        out.append(Vector(spec.name, tuple(tuple(map(float, r)) for r in row),
                                          int(st[i]), tuple(map(float, val)),
                                          "nominal" if bit == 0 else names[bit]))
                        wanted.remove(bit)
                        break
            if not wanted:
                break
    order = {s.name: i for i, s in enumerate(specs)}
    return sorted(out, key=lambda v: (order[v.fn], v.status != 0, v.status))


def emit(specs: list[FunctionSpec], python_text: str, status: dict[str, int],
         prefix: str) -> dict[str, str]:
    """``{"c/PFX_f32_self_test.c": text}``: the float vectors and ``PFX_f32_self_test``."""
    cfg = c_configs(prefix)[1]
    found = vectors(specs, module(python_text), status)
    by_name = {s.name: s.describe() for s in specs}
    rows = [{"fn": v.fn, "what": v.what, "status": v.status, "k": k,
             "args": [{"name": a["name"], "vals": [cfg.literal(x) for x in vals]}
                      for a, vals in zip(by_name[v.fn]["inputs"], v.inputs)],
             "outputs": [cfg.literal(x) for x in v.outputs]} for k, v in enumerate(found)]
    functions = [by_name[n] for n in dict.fromkeys(v.fn for v in found)]
    text = render_template("c_self_test.c.j2", cfg=cfg, kind=cfg.kind, vectors=rows,
                           functions=functions, tol=TOL, lit=cfg.literal)
    return {f"c/{cfg.prefix}self_test.c": text}
