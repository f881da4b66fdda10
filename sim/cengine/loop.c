/* The simulator's C backend: the fixed-step closed loop of sim/run/engine.py (read its
   docstring for the rules), operation for operation in the same order, so that a run
   gives the NumPy engine's numbers in double. Steps are the outer loop and runs the
   inner one; each thread takes a share of the runs (they are independent), and the
   batch ends at the step at which the NumPy engine's ends (every run frozen; with
   stop_when_lost, every run lost: then in one thread, checked at every step). Under
   sampled control the rig loop of rig.c stands between the plant and the law, and a
   rotor lag is integrated with the plant (engine._rk4_lagged). */
#include <math.h>
#include <pthread.h>
#include <stddef.h>
#include <stdlib.h>

#include "sim_engine.h"
#include SIM_HEADER

#define SIM_MAX_THREADS 64

/* Where the records of the error samples go: (samples, r, 6), (., r, 2), (., r, n_state). */
typedef struct {
  double *x, *u, *w, *s;  /* NULL: no records */
  long long *status;
  long long j0;       /* the sample index of the first record */
} Out;

typedef struct Stage Stage;

/* A share of the runs over a chunk of steps. */
typedef struct {
  SimRun *m;
  long long r0, r1, k0, k1;
  const double *noise;
  const long long *slot;
  const Out *out;
  Stage *stages;  /* (r1 - r0) */
} Part;

/* The plant x' = f(x, u); NaN where the generated plant rejects the row. */
static void plant(const SimRun *m, long long r, const double *x, const double *u, double *xd)
{
  if (sim_bad(SIM_FN(plant)(x, u, m->p_plant + m->n_pp * r, xd)))
    for (int i = 0; i < 6; ++i) xd[i] = NAN;
}

/* sim.run.engine.limited_control: the input as the rotors deliver it, and s_dot; under
   sampled control the rig loop's lag compensation comes before the limits (thrusts, or
   the amplifier's voltages). */
static int control(const SimRun *m, long long r, const double *x, const double *s,
                   const double *c, double *u, double *sd)
{
  const double *p = m->p_law + m->n_p * r;
  int st = sim_law(m, x, s, c, p, u, sd);
  if (m->hold) sim_command(m, r, u);
  if (m->rig != NULL) {
    const double *rig = m->rig + 9 * r;   /* physical: 9 entries (l1 .. V_max) */
    double f[2], ua[2];
    int ts = m->volts ? SIM_FN(voltages)(u, rig, f) : SIM_FN(thrusts)(u, rig, f);
    if (sim_bad(ts)) f[0] = f[1] = NAN;
    if (sim_bad(m->volts ? SIM_FN(inputs_from_voltages)(f, rig, ua)
                         : SIM_FN(inputs_from_thrusts)(f, rig, ua)))
      ua[0] = ua[1] = NAN;
    if (m->antiwindup)
      sim_antiwindup(m, x, s, c, p, (ts & SIM_E_THRUST_LIMIT) ? ua : u, sd);
    u[0] = ua[0];
    u[1] = ua[1];
  }
  return st;
}

/* One RK4 step of the plant under the held input u (engine._rk4). */
static void rk4_held(const SimRun *m, long long r, double *x, const double *u, double h)
{
  double k1[6], k2[6], k3[6], k4[6], y[6];
  plant(m, r, x, u, k1);
  for (int i = 0; i < 6; ++i) y[i] = x[i] + h / 2 * k1[i];
  plant(m, r, y, u, k2);
  for (int i = 0; i < 6; ++i) y[i] = x[i] + h / 2 * k2[i];
  plant(m, r, y, u, k3);
  for (int i = 0; i < 6; ++i) y[i] = x[i] + h * k3[i];
  plant(m, r, y, u, k4);
  for (int i = 0; i < 6; ++i) x[i] = x[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

/* One RK4 step of the plant and the rotor lag, ud' = (u - ud) / tau (engine._rk4_lagged). */
static void rk4_lagged(const SimRun *m, long long r, double *x, double *ud, const double *u,
                       double h)
{
  const double tau = m->tau[r];
  double k[4][8], z[8];
  for (int i = 0; i < 6; ++i) z[i] = x[i];
  for (int i = 0; i < 2; ++i) z[6 + i] = ud[i];
  for (int j = 0; j < 4; ++j) {
    plant(m, r, z, z + 6, k[j]);
    for (int i = 0; i < 2; ++i) k[j][6 + i] = (u[i] - z[6 + i]) / tau;
    if (j == 3) break;
    const double a = j < 2 ? h / 2 : h;
    for (int i = 0; i < 6; ++i) z[i] = x[i] + a * k[j][i];
    for (int i = 0; i < 2; ++i) z[6 + i] = ud[i] + a * k[j][6 + i];
  }
  for (int i = 0; i < 6; ++i) x[i] = x[i] + h / 6 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
  for (int i = 0; i < 2; ++i)
    ud[i] = ud[i] + h / 6 * (k[0][6 + i] + 2 * k[1][6 + i] + 2 * k[2][6 + i] + k[3][6 + i]);
}

/* Whether run r's rotors lag (ud is then integrated; else it is ui). */
static int lags(const SimRun *m, long long r)
{
  return m->tau != NULL && m->tau[r] > 0.0;
}

/* The stages of one RK4 step of a run: k1..k4, l1..l4, and the stage's state y, z. */
struct Stage {
  double k[4][6], l[4][2], y[6], z[2];
};

/* The stage state y = x + a k, z = s + a l of a run. */
static void stage_state(Stage *g, const double *x, const double *s, long long ns, int i,
                        double a)
{
  for (int q = 0; q < 6; ++q) g->y[q] = x[q] + a * g->k[i][q];
  for (int q = 0; q < ns; ++q) g->z[q] = s[q] + a * g->l[i][q];
}

/* One RK4 step of plant and controller state, the law evaluated at every stage, for the
   runs r0..r1-1: stage by stage over the runs (the runs' calls are independent, so the
   processor overlaps them); each run's arithmetic is that of engine.run_batch. */
static void rk4_continuous(SimRun *m, long long r0, long long r1, long long k, Stage *g)
{
  const long long ns = m->n_state, nc = m->n_cmd;
  const double h = m->h, *c1 = m->commands + (2 * k + 1) * nc, *c2 = c1 + nc;
  const double a[3] = {h / 2, h / 2, h};
  double u[2];
  for (long long r = r0; r < r1; ++r) {  /* k1 is top()'s */
    Stage *q = g + (r - r0);
    for (int i = 0; i < ns; ++i) q->l[0][i] = m->sd[2 * r + i];
    stage_state(q, m->x + 6 * r, m->s + ns * r, ns, 0, a[0]);
  }
  for (int i = 1; i < 4; ++i)
    for (long long r = r0; r < r1; ++r) {
      Stage *q = g + (r - r0);
      control(m, r, q->y, q->z, i < 3 ? c1 : c2, u, q->l[i]);
      plant(m, r, q->y, u, q->k[i]);
      if (i < 3) stage_state(q, m->x + 6 * r, m->s + ns * r, ns, i, a[i]);
    }
  for (long long r = r0; r < r1; ++r) {
    Stage *q = g + (r - r0);
    double *x = m->x + 6 * r, *s = m->s + ns * r;
    for (int i = 0; i < 6; ++i)
      x[i] = x[i] + h / 6 * (q->k[0][i] + 2 * q->k[1][i] + 2 * q->k[2][i] + q->k[3][i]);
    sim_check(m, r, x, (double)(k + 1) * h, k + 1);
    for (int i = 0; i < ns; ++i)
      s[i] = s[i] + h / 6 * (q->l[0][i] + 2 * q->l[1][i] + 2 * q->l[2][i] + q->l[3][i]);
  }
}

/* The top of step k for run r: start, singular rule, control, peaks, and (continuous
   control) the first RK4 stage at the same state; the law's status. */
static int top(SimRun *m, long long r, long long k, const double *noise, Stage *g)
{
  const long long ns = m->n_state;
  const double *c0 = m->commands + 2 * k * m->n_cmd, *p = m->p_law + m->n_p * r;
  double *x = m->x + 6 * r, *s = m->s + ns * r, xm[6];
  int st;
  for (int i = 0; i < 6; ++i) xm[i] = m->hold ? x[i] + (noise ? noise[6 * r + i] : 0.0) : x[i];
  if (m->hold && m->est != SIM_EST_NONE) sim_sees(m, r, k, xm);
  if (k == 0) sim_start(m, xm, c0, p, s);
  sim_singular(m, r, (double)k * m->h);
  if (m->hold) {
    double *slot = m->buf + 2 * (m->buf_len * r + k % m->buf_len);
    long long back = k - m->delay[r];
    st = control(m, r, xm, s, c0, slot, m->sd + 2 * r);
    back = back > 0 ? back : 0;
    m->u0[2 * r] = m->buf[2 * (m->buf_len * r + back % m->buf_len)];
    m->u0[2 * r + 1] = m->buf[2 * (m->buf_len * r + back % m->buf_len) + 1];
    m->ui[2 * r] = m->u0[2 * r] * m->gain_s;   /* RigLoop.delivers */
    m->ui[2 * r + 1] = m->u0[2 * r + 1] * m->gain_d;
  } else {
    st = control(m, r, x, s, c0, m->u0 + 2 * r, m->sd + 2 * r);
    m->ui[2 * r] = m->u0[2 * r];
    m->ui[2 * r + 1] = m->u0[2 * r + 1];
    plant(m, r, x, m->u0 + 2 * r, g->k[0]);
  }
  if (!lags(m, r) || k == 0)
    for (int i = 0; i < 2; ++i) m->ud[2 * r + i] = m->ui[2 * r + i];
  sim_peaks(m, r, m->ud + 2 * r);
  return st;
}

/* The rest of step k for the runs r0..r1-1: the plant (and controller state) to step
   k + 1; a frozen run's controller state is 0. */
static void integrate(SimRun *m, long long r0, long long r1, long long k, Stage *g)
{
  const long long ns = m->n_state;
  if (m->hold) {
    const double hs = m->h / (double)m->sub;
    for (long long r = r0; r < r1; ++r) {
      double *x = m->x + 6 * r, *s = m->s + ns * r;
      for (long long j = 0; j < m->sub; ++j) {
        if (lags(m, r)) rk4_lagged(m, r, x, m->ud + 2 * r, m->ui + 2 * r, hs);
        else rk4_held(m, r, x, m->ui + 2 * r, hs);
        sim_check(m, r, x, (double)(k + 1) * m->h, k + 1);
      }
      for (int i = 0; i < ns; ++i) s[i] = s[i] + m->h * m->sd[2 * r + i];
    }
  } else {
    rk4_continuous(m, r0, r1, k, g);
  }
  for (long long r = r0; r < r1; ++r)
    if (m->dead_from[r] <= m->n)
      for (int i = 0; i < ns; ++i) m->s[ns * r + i] = 0.0;
}

static int batch_stops(const SimRun *m)
{
  int all_dead = 1, all_lost = 1;
  for (long long r = 0; r < m->r; ++r) {
    all_dead &= m->dead_from[r] <= m->n;
    all_lost &= !isnan(m->t_lost[r]);
  }
  return all_dead || (m->stop_when_lost && all_lost);
}

/* The error sample (j >= 0) of step k for run r: metrics, and records if asked. */
static void record(SimRun *m, long long r, long long j, long long k, int st, const Out *o)
{
  const long long R = m->r, ns = m->n_state;
  if (j < 0) return;
  sim_sample(m, r, j, k, st);
  if (o->x == NULL) return;
  j -= o->j0;
  for (int i = 0; i < 6; ++i) o->x[6 * (R * j + r) + i] = m->x[6 * r + i];
  for (int i = 0; i < 2; ++i) o->u[2 * (R * j + r) + i] = m->ud[2 * r + i];
  for (int i = 0; i < 2; ++i) o->w[2 * (R * j + r) + i] = m->u0[2 * r + i];
  for (int i = 0; i < ns; ++i) o->s[ns * (R * j + r) + i] = m->s[ns * r + i];
  o->status[R * j + r] = st;
}

/* Steps k0..k1-1 of the runs r0..r1-1, each to the end of the chunk or step n. */
static void *rows_advance(void *arg)
{
  Part *p = arg;
  SimRun *m = p->m;
  for (long long k = p->k0; k < p->k1; ++k) {
    const double *nz = p->noise ? p->noise + 6 * m->r * (k - p->k0) : NULL;
    for (long long r = p->r0; r < p->r1; ++r)
      record(m, r, p->slot[k - p->k0], k, top(m, r, k, nz, p->stages + (r - p->r0)),
             p->out);
    if (k == m->n) break;
    integrate(m, p->r0, p->r1, k, p->stages);
  }
  return NULL;
}

/* The batch with stop_when_lost, in one thread: it ends at the first step at which
   every run is frozen or lost, before integrating any run past it. */
static long long serial_advance(SimRun *m, const Part *p)
{
  for (long long k = p->k0; k < p->k1; ++k) {
    const double *nz = p->noise ? p->noise + 6 * m->r * (k - p->k0) : NULL;
    for (long long r = 0; r < m->r; ++r)
      record(m, r, p->slot[k - p->k0], k, top(m, r, k, nz, p->stages + (r - p->r0)),
             p->out);
    if (k == m->n || batch_stops(m)) return k;
    integrate(m, 0, m->r, k, p->stages);
  }
  return -1;
}

long long sim_advance(SimRun *m, long long k0, long long k1, const double *noise,
                      const long long *slot, long long j0, double *rec_x, double *rec_u,
                      double *rec_w, double *rec_s, long long *rec_status)
{
  const long long R = m->r;
  const Out out = {rec_x, rec_u, rec_w, rec_s, rec_status, j0};
  Part parts[SIM_MAX_THREADS];
  pthread_t ids[SIM_MAX_THREADS];
  long long T = m->threads < 1 ? 1 : m->threads > SIM_MAX_THREADS ? SIM_MAX_THREADS : m->threads;
  long long last = 0, started = 0;
  if (T > R) T = R;
  if (k0 == 0)
    for (long long r = 0; r < R; ++r) sim_check(m, r, m->x + 6 * r, 0.0, 0);
  Stage *stages = malloc(sizeof(Stage) * (size_t)(R > 0 ? R : 1));
  if (stages == NULL) return -2;
  for (long long t = 0; t < T; ++t)
    parts[t] = (Part){m, R * t / T, R * (t + 1) / T, k0, k1, noise, slot, &out,
                      stages + R * t / T};
  if (m->stop_when_lost) {
    last = serial_advance(m, &parts[0]);
    free(stages);
    return last;
  }
  /* Without stop_when_lost only "every run frozen" ends the batch early; a frozen run
     does not change, so the runs go on independently (a thread each) to the end of the
     chunk and the batch ends at the step at which the last of them froze. */
  for (long long t = 1; t < T; ++t)
    if (pthread_create(&ids[t], NULL, rows_advance, &parts[t]) != 0) break;
    else started = t;
  for (long long t = started + 1; t < T; ++t) rows_advance(&parts[t]);
  rows_advance(&parts[0]);
  for (long long t = 1; t <= started; ++t) pthread_join(ids[t], NULL);
  free(stages);
  for (long long r = 0; r < R; ++r) {
    if (m->dead_from[r] > m->n) {
      last = -1;
      break;
    }
    if (m->dead_from[r] > last) last = m->dead_from[r];
  }
  if (last >= 0 && last < k1) return last;
  return k1 > m->n ? m->n : -1;
}
