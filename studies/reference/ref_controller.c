/* Hand-written C99 reference of the heli3dof controller (paper Eqs. 55-65) and
 * plant (Eqs. 1-3), double and float. See ref_controller.h for the contract. */
#include "ref_controller.h"

#include <math.h>

static int all_finite(const double *v, int n)
{
    int i;
    for (i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

static int all_finite_f32(const float *v, int n)
{
    int i;
    for (i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

/* The range rule, checked once per p: every entry finite, eps1 in [1e-4, 1e4] and every
   gain k1..k6 in (0, 1e12]. The controllers check per call only eps1 > 0. */
int ref_params_check(const double p[9])
{
    int i;
    if (!all_finite(p, 9) || !(p[2] >= 1e-4 && p[2] <= 1e4)) return REF_E_PARAM;
    for (i = 3; i < 9; ++i)
        if (!(p[i] > 0.0 && p[i] <= 1e12)) return REF_E_PARAM;
    return REF_OK;
}

int ref_f32_params_check(const float p[9])
{
    int i;
    if (!all_finite_f32(p, 9) || !(p[2] >= 1e-4f && p[2] <= 1e4f)) return REF_E_PARAM;
    for (i = 3; i < 9; ++i)
        if (!(p[i] > 0.0f && p[i] <= 1e12f)) return REF_E_PARAM;
    return REF_OK;
}

int ref_controller(const double x[6], const double ref[10], const double p[9], double u[2])
{
    u[0] = 0.0;
    u[1] = 0.0;
    if (!all_finite(x, 6) || !all_finite(ref, 10) || !all_finite(p, 9)) return REF_E_NONFINITE;
    if (!(p[2] > 0.0)) return REF_E_PARAM;
    {
        const double eps = p[0], om2 = p[1], phid = x[5], tb2 = ref[7], tb3 = ref[8];
        const double s = sin(x[4]), c = cos(x[4]);
        const double es = eps * s, ec = eps * c, phid2 = phid * phid;
        int status = REF_OK;
        double cs = c, a = tb2 + om2;
        if (fabs(c) < 1e-2) { cs = copysign(1e-2, c); status |= REF_E_COS_PHI; }
        if (a < 1e-2) { a = 1e-2; status |= REF_E_THRUST; }
        {
            const double ic = 1.0 / cs, ia = 1.0 / a, ie1 = 1.0 / p[2];
            const double t = s * ic, phid_ic2 = phid * ic * ic;
            /* Eqs. 57, 60, 61 as k1/eps1^2 and k2/eps1 times the unscaled errors
               (the gains bound the scale: no spurious overflow in the product). */
            const double e1 = x[2] + ec - ref[5], e2 = x[3] - es * phid - ref[6];
            const double v1 = tb2 - (p[4] * ie1) * e2 - (p[3] * (ie1 * ie1)) * e1;
            const double us = (v1 + om2) * ic + eps * phid2;           /* Eqs. 55-56 */
            const double e3 = x[0] - es - ref[0];                      /* Eq. 62 */
            const double e4 = x[1] - ec * phid - ref[1];               /* Eq. 63 */
            const double e5 = -a * t - ref[2];                         /* Eq. 64 */
            const double e6 = -tb3 * t - a * phid_ic2 - ref[3];        /* Eq. 65 */
            const double v2 = ref[4] - p[8] * e6 - p[7] * e5 - p[6] * e4 - p[5] * e3; /* Eq. 59 */
            /* Eq. 58, sign of 2 phid^2 tan(phi) as derived (printed Eq. 29 is opposite). */
            const double ud = -2.0 * phid2 * t
                              - (cs * cs * ia) * (v2 + ref[9] * t + 2.0 * tb3 * phid_ic2);
            if (!isfinite(us) || !isfinite(ud)) return status | REF_E_OVERFLOW;
            u[0] = us;
            u[1] = ud;
        }
        return status;
    }
}

int ref_plant(const double x[6], const double u[2], const double p[9], double xdot[6])
{
    int i;
    for (i = 0; i < 6; ++i) xdot[i] = 0.0;
    if (!all_finite(x, 6) || !all_finite(u, 2) || !all_finite(p, 9)) return REF_E_NONFINITE;
    {
        const double s = sin(x[4]), c = cos(x[4]), eud = p[0] * u[1];
        const double psidd = -u[0] * s + eud * c;         /* Eq. 2 */
        const double thdd = u[0] * c + eud * s - p[1];    /* Eq. 1 */
        if (!isfinite(psidd) || !isfinite(thdd)) return REF_E_OVERFLOW;
        xdot[0] = x[1];
        xdot[1] = psidd;
        xdot[2] = x[3];
        xdot[3] = thdd;
        xdot[4] = x[5];
        xdot[5] = u[1];                                   /* Eq. 3 */
    }
    return REF_OK;
}

int ref_f32_controller(const float x[6], const float ref[10], const float p[9], float u[2])
{
    u[0] = 0.0f;
    u[1] = 0.0f;
    if (!all_finite_f32(x, 6) || !all_finite_f32(ref, 10) || !all_finite_f32(p, 9))
        return REF_E_NONFINITE;
    if (!(p[2] > 0.0f)) return REF_E_PARAM;
    {
        const float eps = p[0], om2 = p[1], phid = x[5], tb2 = ref[7], tb3 = ref[8];
        const float s = sinf(x[4]), c = cosf(x[4]);
        const float es = eps * s, ec = eps * c, phid2 = phid * phid;
        int status = REF_OK;
        float cs = c, a = tb2 + om2;
        if (fabsf(c) < 1e-2f) { cs = copysignf(1e-2f, c); status |= REF_E_COS_PHI; }
        if (a < 1e-2f) { a = 1e-2f; status |= REF_E_THRUST; }
        {
            const float ic = 1.0f / cs, ia = 1.0f / a, ie1 = 1.0f / p[2];
            const float t = s * ic, phid_ic2 = phid * ic * ic;
            /* Eqs. 57, 60, 61 as k1/eps1^2 and k2/eps1 times the unscaled errors
               (the gains bound the scale: no spurious overflow in the product). */
            const float e1 = x[2] + ec - ref[5], e2 = x[3] - es * phid - ref[6];
            const float v1 = tb2 - (p[4] * ie1) * e2 - (p[3] * (ie1 * ie1)) * e1;
            const float us = (v1 + om2) * ic + eps * phid2;           /* Eqs. 55-56 */
            const float e3 = x[0] - es - ref[0];                      /* Eq. 62 */
            const float e4 = x[1] - ec * phid - ref[1];               /* Eq. 63 */
            const float e5 = -a * t - ref[2];                         /* Eq. 64 */
            const float e6 = -tb3 * t - a * phid_ic2 - ref[3];        /* Eq. 65 */
            const float v2 = ref[4] - p[8] * e6 - p[7] * e5 - p[6] * e4 - p[5] * e3; /* Eq. 59 */
            const float ud = -2.0f * phid2 * t
                             - (cs * cs * ia) * (v2 + ref[9] * t + 2.0f * tb3 * phid_ic2);
            if (!isfinite(us) || !isfinite(ud)) return status | REF_E_OVERFLOW;
            u[0] = us;
            u[1] = ud;
        }
        return status;
    }
}

int ref_f32_plant(const float x[6], const float u[2], const float p[9], float xdot[6])
{
    int i;
    for (i = 0; i < 6; ++i) xdot[i] = 0.0f;
    if (!all_finite_f32(x, 6) || !all_finite_f32(u, 2) || !all_finite_f32(p, 9))
        return REF_E_NONFINITE;
    {
        const float s = sinf(x[4]), c = cosf(x[4]), eud = p[0] * u[1];
        const float psidd = -u[0] * s + eud * c;          /* Eq. 2 */
        const float thdd = u[0] * c + eud * s - p[1];     /* Eq. 1 */
        if (!isfinite(psidd) || !isfinite(thdd)) return REF_E_OVERFLOW;
        xdot[0] = x[1];
        xdot[1] = psidd;
        xdot[2] = x[3];
        xdot[3] = thdd;
        xdot[4] = x[5];
        xdot[5] = u[1];                                   /* Eq. 3 */
    }
    return REF_OK;
}
