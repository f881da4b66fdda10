/* The simulator's C backend: what sim.run.metrics.Metrics accumulates, run by run: at
   every step (Metrics.check, the peaks of Metrics.update, Metrics.singular) and at the
   error samples (the errors of Metrics.update, Metrics.guards), in the NumPy order. */
#include <math.h>
#include <stddef.h>

#include "sim_engine.h"
#include SIM_HEADER

#define HALF_PI (0.5 * 3.14159265358979323846)

/* Metrics.check for one run at time t: loss flags, peaks, frozen state. */
void sim_check(SimRun *m, long long r, double *x, double t, long long k_next)
{
  double *fr = m->frozen + 6 * r;
  int finite = 1, newly, why = 0;
  for (int i = 0; i < 6; ++i) finite &= isfinite(x[i]) != 0;
  newly = m->dead_from[r] > m->n && !finite;
  if (newly) m->dead_from[r] = k_next;
  int dead = m->dead_from[r] <= m->n;
  for (int i = 0; i < 6; ++i) {
    if (dead) x[i] = fr[i];
    fr[i] = x[i];
  }
  double phi = dead ? 0.0 : fabs(x[4]), theta = dead ? 0.0 : fabs(x[2]);
  if (phi > m->peak_phi[r]) m->peak_phi[r] = phi;
  if (theta > m->peak_theta[r]) m->peak_theta[r] = theta;
  why = newly ? 3 : phi >= HALF_PI ? 1 : theta >= HALF_PI ? 2 : 0;
  if (why && isnan(m->t_lost[r])) {
    m->why[r] = why;
    m->t_lost[r] = t;
  }
}

/* Metrics.update's peaks at every step (frozen runs keep theirs). */
void sim_peaks(SimRun *m, long long r, const double *u)
{
  if (m->dead_from[r] <= m->n) return;
  double *pu = m->peak_u + 2 * r;
  pu[0] = fmax(pu[0], fabs(u[0]));
  pu[1] = fmax(pu[1], fabs(u[1]));
  if (m->thrust_a != NULL) {
    const double *a = m->thrust_a;
    double *fr = m->f_range + 4 * r;
    double f1 = a[0] * u[0] + a[1] * u[1], f2 = a[2] * u[0] + a[3] * u[1];
    fr[0] = fmin(fr[0], f1);
    fr[1] = fmax(fr[1], f1);
    fr[2] = fmin(fr[2], f2);
    fr[3] = fmax(fr[3], f2);
  }
}

/* Metrics.singular: the dynamic extension at |ubar_s| < UBAR_MIN loses control. */
void sim_singular(SimRun *m, long long r, double t)
{
  if (m->law != SIM_LAW_DYNEXT || m->dead_from[r] <= m->n) return;
  if (!(fabs(m->s[m->n_state * r]) < m->ubar_min)) return;
  if (isnan(m->t_singular[r])) m->t_singular[r] = t;
  if (isnan(m->t_lost[r])) {
    m->why[r] = 4;
    m->t_lost[r] = t;
  }
}

/* Metrics.update's errors and Metrics.guards at error sample j (step k) of run r. */
void sim_sample(SimRun *m, long long r, long long j, long long k, int st)
{
  const double t = (double)k * m->h, *ref = m->ref_s + 10 * j, *cmd = m->cmd_s + 6 * j;
  const double *x = m->x + 6 * r;
  double e[4], y[4];
  if (m->dead_from[r] <= k) {
    e[0] = e[1] = e[2] = e[3] = NAN;
  } else {
    if (sim_bad(SIM_FN(flat_outputs)(x, m->p_flat + m->n_pp * r, y))) y[0] = y[2] = NAN;
    e[0] = y[0] - ref[0];
    e[1] = y[2] - ref[5];
    e[2] = x[0] - cmd[0];
    e[3] = x[2] - cmd[3];
  }
  for (int i = 0; i < 4; ++i) {
    m->sq[4 * r + i] += isnan(e[i]) ? 0.0 : e[i] * e[i];
    if (m->dead_from[r] > k) m->last[4 * r + i] = e[i];  /* frozen: NaN (engine.py) */
    if (fabs(e[i]) > m->settle_tol) m->settle[4 * r + i] = t;
  }
  if (t >= m->t_tail - 1e-12)
    for (int i = 0; i < 2; ++i) {
      m->tail[2 * r + i] = fmax(m->tail[2 * r + i], fabs(e[i]));
      m->tail_sq[2 * r + i] += isnan(e[i]) ? 0.0 : e[i] * e[i];
    }
  if (!(m->t_lost[r] < t - 1e-12)) {
    m->guard_samples[r] += 1.0;
    for (int i = 0; i < 3; ++i) m->guard_on[3 * r + i] += (st & m->guard_bits[i]) != 0;
  }
}
