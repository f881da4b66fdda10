/* The simulator's C backend: one call of a control law of the generated C, in double
   (prefix_*) or in the target's float code (prefix_f32_*, arguments rounded to
   float and results widened back), with the NumPy engine's convention for a row the
   generated function rejects (sim.model.laws.guarded): its outputs are NaN. A law the
   folder does not emit (SIM_NO_<LAW>) is never asked for: sim/cengine/engine.py runs
   only the folder's laws. */
#include <math.h>
#include <stddef.h>

#include "sim_engine.h"
#include SIM_HEADER
#include SIM_HEADER_F32

#define BAD (SIM_E_NONFINITE | SIM_E_PARAM | SIM_E_OVERFLOW)

static void narrow(const double *a, float *b, int n)
{
  for (int i = 0; i < n; ++i) b[i] = (float)a[i];
}

static void widen(const float *a, double *b, int n)
{
  for (int i = 0; i < n; ++i) b[i] = (double)a[i];
}

static void set_nan(double *v, int n)
{
  for (int i = 0; i < n; ++i) v[i] = NAN;
}

/* The law's (u, s_dot) in double; returns its status. */
static int law_double(int law, const double *x, const double *s, const double *c,
                      const double *p, double *u, double *sd)
{
  (void)s;
  (void)sd;
  switch (law) {
  case SIM_LAW_TWO_TIMESCALE: return SIM_FN(controller)(x, c, p, u);
#ifndef SIM_NO_PRINTED
  case SIM_LAW_PRINTED: return SIM_FN(printed_controller)(x, c, p, u);
#endif
  case SIM_LAW_BASELINE: return SIM_FN(baseline)(x, c, p, u);
#ifndef SIM_NO_DYNEXT
  case SIM_LAW_DYNEXT: return SIM_FN(dynext_controller)(x, s, c, p, u, sd);
#endif
#ifndef SIM_NO_INTEGRAL
  case SIM_LAW_INTEGRAL: return SIM_FN(integral_controller)(x, s, c, p, u, sd);
#endif
  default: return SIM_E_PARAM;
  }
}

/* The same in the target's float code. */
static int law_float(int law, const double *x, const double *s, const double *c,
                     const double *p, int nc, int np, double *u, double *sd)
{
  float xf[6], sf[2] = {0.0f, 0.0f}, cf[10], pf[SIM_MAX_P], uf[2], sdf[2];
  int st = SIM_E_PARAM;
  narrow(x, xf, 6);
  narrow(c, cf, nc);
  narrow(p, pf, np);
  if (law >= SIM_LAW_DYNEXT) narrow(s, sf, 2);
  switch (law) {
  case SIM_LAW_TWO_TIMESCALE: st = SIM_FN(f32_controller)(xf, cf, pf, uf); break;
#ifndef SIM_NO_PRINTED
  case SIM_LAW_PRINTED: st = SIM_FN(f32_printed_controller)(xf, cf, pf, uf); break;
#endif
  case SIM_LAW_BASELINE: st = SIM_FN(f32_baseline)(xf, cf, pf, uf); break;
#ifndef SIM_NO_DYNEXT
  case SIM_LAW_DYNEXT: st = SIM_FN(f32_dynext_controller)(xf, sf, cf, pf, uf, sdf); break;
#endif
#ifndef SIM_NO_INTEGRAL
  case SIM_LAW_INTEGRAL: st = SIM_FN(f32_integral_controller)(xf, sf, cf, pf, uf, sdf); break;
#endif
  default: break;
  }
  widen(uf, u, 2);
  if (law >= SIM_LAW_DYNEXT) widen(sdf, sd, 2);
  return st;
}

int sim_law(const SimSetup *m, const double *x, const double *s, const double *c,
            const double *p, double *u, double *sd)
{
  int st = m->f32 ? law_float(m->law, x, s, c, p, m->n_cmd, m->n_p, u, sd)
                  : law_double(m->law, x, s, c, p, u, sd);
  if (st & BAD) {
    set_nan(u, 2);
    set_nan(sd, m->n_state);
  }
  return st;
}

void sim_antiwindup(const SimSetup *m, const double *x, const double *s, const double *c,
                    const double *p, const double *ua, double *sd)
{
#ifdef SIM_NO_INTEGRAL
  (void)m, (void)x, (void)s, (void)c, (void)p, (void)ua;
  set_nan(sd, 2);
#else
  int st;
  if (m->f32) {
    float xf[6], sf[2], cf[10], pf[SIM_MAX_P], uaf[2], sdf[2];
    narrow(x, xf, 6);
    narrow(s, sf, 2);
    narrow(c, cf, 10);
    narrow(p, pf, m->n_p);
    narrow(ua, uaf, 2);
    st = SIM_FN(f32_integral_antiwindup)(xf, sf, cf, pf, uaf, sdf);
    widen(sdf, sd, 2);
  } else {
    st = SIM_FN(integral_antiwindup)(x, s, c, p, ua, sd);
  }
  if (st & BAD) set_nan(sd, 2);
#endif
}

void sim_start(const SimSetup *m, const double *x, const double *c, const double *p, double *s)
{
  int st = SIM_E_PARAM;
  if (m->law != SIM_LAW_DYNEXT) {
    for (int i = 0; i < m->n_state; ++i) s[i] = 0.0;
    return;
  }
#ifdef SIM_NO_DYNEXT
  (void)x, (void)c, (void)p;
#else
  if (m->f32) {
    float xf[6], cf[10], pf[SIM_MAX_P], sf[2];
    narrow(x, xf, 6);
    narrow(c, cf, 10);
    narrow(p, pf, m->n_p);
    st = SIM_FN(f32_dynext_init)(xf, cf, pf, sf);
    widen(sf, s, 2);
  } else {
    st = SIM_FN(dynext_init)(x, c, p, s);
  }
#endif
  if (st & BAD) set_nan(s, 2);
}

int sim_bad(int status)
{
  return (status & BAD) != 0;
}
