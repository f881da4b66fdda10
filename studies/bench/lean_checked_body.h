/* Body of the lean controller with every per-call contract check (studies/bench/lean_checked.c
 * includes it once per precision with REAL, L(v) (a literal), SIN, COS, FABS, COPYSIGN,
 * NAME, LAW and SLOW defined). Hand-written: the law of lean_controller.c, the guards of
 * Eqs. 56-58 with their status bits, NULL, NaN/Inf, eps1 > 0 and overflow handled as the
 * contract says (DESIGN.md, "Parameters are checked once": the range rule is
 * heli3dof_params_check's, called when p changes, not here), each check in the cheapest
 * form known:
 * - NULL: one test per pointer;
 * - eps1 > 0: one comparison;
 * - NaN/Inf: a NaN or Inf input reaches u_s or u_d through + - * or a numerator, except
 *   eps1 (1/Inf = 0), so (u_s + u_d + eps1) * 0 is zero exactly when no input needs the
 *   entry-by-entry test (a status bit or a non-zero probe sends the call to SLOW);
 * - guards: the fast path evaluates the law unguarded, and SLOW again with the guards.
 * The gains multiply their powers of 1/eps1 first (k1/eps1^2 one factor), as the
 * generated law does, so no product overflows where the textbook law is finite. */
/* Eqs. 55-65 for sin, cos of phi, cos phi and a = thb_c'' + Omega2 as guarded (cs, a). */
static inline void LAW(const REAL x[6], const REAL ref[10], const REAL p[9], REAL s, REAL c,
                       REAL cs, REAL a, REAL u[2])
{
    const REAL phid = x[5], tb3 = ref[8], es = p[0] * s, ec = p[0] * c, phid2 = phid * phid;
    const REAL ic = 1 / cs, ia = 1 / a, ie1 = 1 / p[2];
    const REAL t = s * ic, phid_ic2 = phid * ic * ic;
    const REAL e1 = x[2] + ec - ref[5];                          /* Eq. 60 times eps1^2 */
    const REAL e2 = x[3] - es * phid - ref[6];                   /* Eq. 61 times eps1 */
    const REAL v1 = ref[7] - (p[4] * ie1) * e2 - (p[3] * (ie1 * ie1)) * e1;     /* Eq. 57 */
    const REAL e5 = -a * t - ref[2];                                            /* Eq. 64 */
    const REAL e6 = -tb3 * t - a * phid_ic2 - ref[3];                           /* Eq. 65 */
    const REAL v2 = ref[4] - p[8] * e6 - p[7] * e5 - p[6] * (x[1] - ec * phid - ref[1])
                    - p[5] * (x[0] - es - ref[0]);                              /* Eq. 59 */
    u[0] = (v1 + p[1]) * ic + p[0] * phid2;                                     /* Eqs. 55-56 */
    u[1] = -2 * phid2 * t - (cs * cs * ia) * (v2 + ref[9] * t + 2 * tb3 * phid_ic2); /* Eq. 58 */
}

/* Where the fast path gives up: the guarded law and the status of every check. Out of
   line, so that no value of the fast path lives on into it. */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static int SLOW(const REAL x[6], const REAL ref[10], const REAL p[9], REAL u[2])
{
    const REAL s = SIN(x[4]), c = COS(x[4]), a = ref[7] + p[1];
    const int guard = (FABS(c) < L(1e-2)) | ((a < L(1e-2)) << 1);
    REAL v[2], probe = 0;
    int i, status = 0;
    for (i = 0; i < 6; ++i) probe += x[i] * 0;
    for (i = 0; i < 10; ++i) probe += ref[i] * 0;
    for (i = 0; i < 9; ++i) probe += p[i] * 0;
    u[0] = u[1] = 0;
    if (probe != 0) return HELI3DOF_E_NONFINITE;
    if (!(p[2] > 0)) return HELI3DOF_E_PARAM;
    LAW(x, ref, p, s, c, guard & 1 ? COPYSIGN(L(1e-2), c) : c, guard & 2 ? L(1e-2) : a, v);
    status = (guard & 1 ? HELI3DOF_E_COS_PHI : 0) | (guard & 2 ? HELI3DOF_E_THRUST : 0);
    if (!isfinite(v[0]) || !isfinite(v[1])) return status | HELI3DOF_E_OVERFLOW;
    u[0] = v[0];
    u[1] = v[1];
    return status;
}

int NAME(const REAL x[6], const REAL ref[10], const REAL p[9], REAL u[2])
{
    REAL s, c, a, v[2], probe;
    if (!x || !ref || !p || !u) {
        if (u) u[0] = u[1] = 0;
        return HELI3DOF_E_NULL;
    }
    s = SIN(x[4]);
    c = COS(x[4]);
    a = ref[7] + p[1];
    LAW(x, ref, p, s, c, c, a, v);                     /* fast path: no guard on the way */
    probe = (v[0] + v[1] + p[2]) * 0;
    if (probe != probe || FABS(c) < L(1e-2) || a < L(1e-2) || p[2] <= 0)
        return SLOW(x, ref, p, u);
    u[0] = v[0];
    u[1] = v[1];
    return 0;
}
