/* The limit the benchmark compares with: the two-timescale law of Eqs. 55-65
 * written by hand as lean as it goes, with no check at all (no NULL, NaN/Inf,
 * parameter or singular-state test, no guard, no status): one sin/cos pair
 * (gcc merges them into one sincos), one division per denominator (cos phi,
 * thb_c'' + Omega2, eps1). sin/cos come first: nothing is loaded before the
 * call only to be saved and restored around it (10 instructions fewer on x86).
 * Same argument orders as heli3dof_controller; it returns 0 always. Only for
 * studies/bench/: its outputs are undefined where the law is singular. */
#include "lean_controller.h"

#include <math.h>

int lean_controller(const double x[6], const double ref[10], const double p[9], double u[2])
{
    const double s = sin(x[4]), c = cos(x[4]);
    const double eps = p[0], om2 = p[1], phid = x[5], tb2 = ref[7], tb3 = ref[8];
    const double es = eps * s, ec = eps * c, phid2 = phid * phid, a = tb2 + om2;
    const double ic = 1.0 / c, ia = 1.0 / a, ie1 = 1.0 / p[2];
    const double t = s * ic, phid_ic2 = phid * ic * ic;
    const double e1 = (x[2] + ec - ref[5]) * (ie1 * ie1);                      /* Eq. 60 */
    const double e2 = (x[3] - es * phid - ref[6]) * ie1;                       /* Eq. 61 */
    const double v1 = tb2 - p[4] * e2 - p[3] * e1;                             /* Eq. 57 */
    const double e5 = -a * t - ref[2];                                         /* Eq. 64 */
    const double e6 = -tb3 * t - a * phid_ic2 - ref[3];                        /* Eq. 65 */
    const double v2 = ref[4] - p[8] * e6 - p[7] * e5 - p[6] * (x[1] - ec * phid - ref[1])
                      - p[5] * (x[0] - es - ref[0]);                           /* Eq. 59 */
    u[0] = (v1 + om2) * ic + eps * phid2;                                      /* Eqs. 55-56 */
    u[1] = -2.0 * phid2 * t - (c * c * ia) * (v2 + ref[9] * t + 2.0 * tb3 * phid_ic2); /* Eq. 58 */
    return 0;
}

int lean_f32_controller(const float x[6], const float ref[10], const float p[9], float u[2])
{
    const float s = sinf(x[4]), c = cosf(x[4]);
    const float eps = p[0], om2 = p[1], phid = x[5], tb2 = ref[7], tb3 = ref[8];
    const float es = eps * s, ec = eps * c, phid2 = phid * phid, a = tb2 + om2;
    const float ic = 1.0f / c, ia = 1.0f / a, ie1 = 1.0f / p[2];
    const float t = s * ic, phid_ic2 = phid * ic * ic;
    const float e1 = (x[2] + ec - ref[5]) * (ie1 * ie1);                       /* Eq. 60 */
    const float e2 = (x[3] - es * phid - ref[6]) * ie1;                        /* Eq. 61 */
    const float v1 = tb2 - p[4] * e2 - p[3] * e1;                              /* Eq. 57 */
    const float e5 = -a * t - ref[2];                                          /* Eq. 64 */
    const float e6 = -tb3 * t - a * phid_ic2 - ref[3];                         /* Eq. 65 */
    const float v2 = ref[4] - p[8] * e6 - p[7] * e5 - p[6] * (x[1] - ec * phid - ref[1])
                     - p[5] * (x[0] - es - ref[0]);                            /* Eq. 59 */
    u[0] = (v1 + om2) * ic + eps * phid2;                                      /* Eqs. 55-56 */
    u[1] = -2.0f * phid2 * t - (c * c * ia) * (v2 + ref[9] * t + 2.0f * tb3 * phid_ic2); /* Eq. 58 */
    return 0;
}
