"""The rig vendor's lab controller: LQR with integral action on elevation and travel at hover.

The design linearizes the emitted plant (``plant_jacobian_x``, ``plant_jacobian_u``
of the generated package) at the hover equilibrium ``x = 0, u = (Omega2, 0)`` with
the controller's ``p``, augments it with the integrators ``z' = (psi - psib_c,
theta - thb_c)`` and solves the LQR problem with python-control's ``control.lqr``
(extra ``control``) for Bryson's-rule weights: ``Q = diag(1 / dx_i^2)``,
``R = diag(1 / du_j^2)`` from the acceptable deviations of
:data:`sim.model.law_gains.LQR_DEVIATIONS` and ``LQR_INPUT_DEVIATIONS``.

``python -m sim.model.lqr [--params lab|vtol]`` prints the design: weights, gain and
the closed-loop eigenvalues.
"""
from __future__ import annotations

import importlib.util
import sys
from typing import Sequence

import numpy as np

from heli3dof import generated
from sim.model.law_gains import LQR_DEVIATIONS, LQR_INPUT_DEVIATIONS

#: Rows of ``C`` in ``z' = C (x - x_c)``: psi and theta.
Z_OF_X = np.array([[1.0, 0, 0, 0, 0, 0], [0, 0, 1.0, 0, 0, 0]])


def require_control() -> None:
    """Raises ValueError (one line, naming the extra) if python-control is missing."""
    if importlib.util.find_spec("control") is None:
        raise ValueError("--law lqr-integral: its LQR design needs python-control: "
                         "pip install 'heli3dof[control]'")


def hover_jacobians(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(A, B)`` of the emitted plant at hover ``x = 0, u = (Omega2, 0)`` for the
    controller's ``p`` (9 entries, ``p[1] = Omega2``)."""
    p = np.asarray(p, dtype=float)
    x0, u0 = np.zeros(6), np.array([p[1], 0.0])
    return generated.plant_jacobian_x(x0, u0, p), generated.plant_jacobian_u(x0, u0, p)


def augmented(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The 8-state model of ``(x - x_c, z)``: ``[[A, 0], [C, 0]]`` and ``[B; 0]``."""
    return np.block([[a, np.zeros((6, 2))], [Z_OF_X, np.zeros((2, 2))]]), np.vstack(
        [b, np.zeros((2, 2))])


def weights(state_dev: Sequence[float] = LQR_DEVIATIONS,
            input_dev: Sequence[float] = LQR_INPUT_DEVIATIONS) -> tuple[np.ndarray, np.ndarray]:
    """Bryson's rule: ``Q = diag(1/dx^2)`` (8), ``R = diag(1/du^2)`` (2)."""
    return np.diag(1.0 / np.square(state_dev)), np.diag(1.0 / np.square(input_dev))


def design(p: np.ndarray) -> np.ndarray:
    """The gain ``K`` (2, 8) of ``u = (Omega2, 0) - K (x - x_c, z)`` for the controller's ``p``.

    Raises:
        ValueError: python-control is missing, or the hover model is not stabilizable.
    """
    require_control()
    import control as ct

    a, b = augmented(*hover_jacobians(p))
    q, r = weights()
    try:
        k, _, _ = ct.lqr(a, b, q, r)
    except Exception as exc:  # noqa: BLE001 - python-control reports a failed design many ways
        raise ValueError(f"--law lqr-integral: no LQR design for epsilon = {p[0]:g}, "
                         f"Omega2 = {p[1]:g} ({type(exc).__name__}: {exc})".splitlines()[0]) from None
    return np.asarray(k, dtype=float)


def closed_loop_eigenvalues(p: np.ndarray, k: np.ndarray | None = None) -> np.ndarray:
    """Eigenvalues of ``A_aug - B_aug K`` (8), sorted by real part then imaginary part;
    ``K`` defaults to :func:`design` of ``p``."""
    a, b = augmented(*hover_jacobians(p))
    k = design(p) if k is None else np.asarray(k, dtype=float)
    eig = np.linalg.eigvals(a - b @ k)
    return eig[np.lexsort((eig.imag, eig.real))]


def law_rows(p_ctrl: np.ndarray) -> np.ndarray:
    """The LQR law's ``p`` rows ``(epsilon, Omega2, K row-major)``, (R, 18), for the
    controller rows ``p_ctrl`` (R, 9): one design per distinct row."""
    p_ctrl = np.atleast_2d(np.asarray(p_ctrl, dtype=float))
    rows, inverse = np.unique(p_ctrl, axis=0, return_inverse=True)
    gains = np.stack([design(row).ravel() for row in rows])
    return np.column_stack([p_ctrl[:, :2], gains[np.ravel(inverse)]])


def main(argv: Sequence[str] | None = None) -> int:
    """Prints the design for a parameter set (default lab)."""
    from heli3dof.cli import Parser
    from heli3dof.models import DEFAULT_GAINS, PARAM_SETS

    ap = Parser(prog="python -m sim.model.lqr", description=main.__doc__)
    ap.add_argument("--params", default="lab", choices=sorted(PARAM_SETS))
    args = ap.parse_args(argv)
    p = DEFAULT_GAINS.vector(PARAM_SETS[args.params])
    try:
        k = design(p)
    except ValueError as exc:
        ap.error(str(exc))
    q, r = weights()
    np.set_printoptions(precision=6, suppress=False, linewidth=120)
    print(f"LQR with integral action at hover, {args.params}: epsilon = {p[0]:.6g}, "
          f"Omega2 = {p[1]:.6g} rad/s^2")
    print("state (x - x_c, z): psi, psi', theta, theta', phi, phi', z_psi, z_theta")
    print(f"Bryson deviations: states {list(LQR_DEVIATIONS)}, inputs {list(LQR_INPUT_DEVIATIONS)}")
    print(f"Q diagonal {np.diag(q)}\nR diagonal {np.diag(r)}")
    print(f"K (rows u_s, u_d) =\n{k}")
    print("closed-loop eigenvalues:")
    for e in closed_loop_eigenvalues(p, k):
        print(f"  {e.real:+.6f} {e.imag:+.6f}j")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
