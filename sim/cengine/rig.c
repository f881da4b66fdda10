/* The simulator's C backend: the rig as its firmware sees it (sim.run.rig_io.RigLoop),
   run by run and in its order: the encoder angles, the emitted estimator of the law's
   module, and its rotor-lag compensation of the input written. */
#include <math.h>
#include <stddef.h>

#include "sim_engine.h"
#include SIM_HEADER

static double finite_or_zero(double v)
{
  return isfinite(v) ? v : 0.0;  /* rig_io._finite: lost rows kept out of the estimator */
}

/* RigLoop.sees at step k: xm (state plus noise) becomes what the law sees. At k = 0 the
   estimator starts on the angles read and the law sees them with its starting rates;
   after that the estimator steps with the input written over the previous sample (u0,
   still that of step k - 1). The angles are rounded to the nearest count, ties to even
   (numpy.round's rule, nearbyint in the default rounding mode). */
void sim_sees(SimRun *m, long long r, long long k, double *xm)
{
  double y[3], u[2], s_next[SIM_MAX_EST], xhat[6];
  double *s = m->s_est + m->n_se * r;
  const double *p = m->p_est + m->n_pp * r, *q = m->q + m->n_q * r;
  const int obs = m->est == SIM_EST_OBSERVER;
  for (int i = 0; i < 3; ++i) {
    y[i] = finite_or_zero(xm[2 * i]);
    if (m->steps != NULL) y[i] = nearbyint(y[i] / m->steps[3 * r + i]) * m->steps[3 * r + i];
  }
  if (k == 0) {
    if (obs) SIM_FN(estimator_init)(y, p, q, s);
    else SIM_FN(differentiator_init)(y, p, q, s);
    for (int i = 0; i < 6; ++i) xm[i] = s[i];
    for (int i = 0; i < 3; ++i) xm[2 * i] = y[i];
    return;
  }
  for (int i = 0; i < 2; ++i) u[i] = finite_or_zero(m->u0[2 * r + i]);
  if (obs) SIM_FN(estimator_update)(s, y, u, p, q, s_next, xhat);
  else SIM_FN(differentiator_update)(s, y, u, p, q, s_next, xhat);
  for (int i = 0; i < m->n_se; ++i) s[i] = s_next[i];
  for (int i = 0; i < 6; ++i) xm[i] = xhat[i];
}

/* RigLoop.command: the input to write for the law's u, lag_command's where the
   estimator's motor_lag (q entry 5) is > 0; a non-finite entry stays as it is. */
void sim_command(const SimRun *m, long long r, double *u)
{
  double uf[2], uc[2];
  if (m->est == SIM_EST_NONE) return;
  const double *q = m->q + m->n_q * r;
  if (!(q[5] > 0.0)) return;
  for (int i = 0; i < 2; ++i) uf[i] = finite_or_zero(u[i]);
  SIM_FN(lag_command)(uf, m->s_est + m->n_se * r, q, uc);
  for (int i = 0; i < 2; ++i)
    if (isfinite(u[i])) u[i] = uc[i];
}
