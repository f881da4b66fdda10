/* The simulator's C backend (sim/cengine): the batched fixed-step closed loop of
   sim/run/engine.py, run by run and step by step on the generated C. Every field of
   SimRun is 8 bytes (long long, double or a pointer), so sim/cengine/library.py
   mirrors it with ctypes without padding questions.

   The library is built for the package's generated C (prefix heli3dof) or for a law
   folder's (sim/cengine/build.py passes -DSIM_PFX=prefix, SIM_HEADER, SIM_HEADER_F32 and
   SIM_NO_<LAW> for the laws the folder does not emit); SIM_FN(name) is prefix_name. */
#ifndef SIM_ENGINE_H
#define SIM_ENGINE_H

#ifndef SIM_PFX
#define SIM_PFX heli3dof
#define SIM_HEADER "heli3dof.h"
#define SIM_HEADER_F32 "heli3dof_f32.h"
#endif
#define SIM_CAT_(a, b) a##_##b
#define SIM_CAT(a, b) SIM_CAT_(a, b)
#define SIM_FN(name) SIM_CAT(SIM_PFX, name)

/* The status bits the engine reads (the same under every prefix: the interface's). */
#define SIM_E_NONFINITE 1
#define SIM_E_PARAM 8
#define SIM_E_OVERFLOW 16
#define SIM_E_THRUST_LIMIT 128

#define SIM_LAW_TWO_TIMESCALE 0
#define SIM_LAW_PRINTED 1
#define SIM_LAW_BASELINE 2
#define SIM_LAW_DYNEXT 3
#define SIM_LAW_INTEGRAL 4
#define SIM_MAX_P 16
#define SIM_EST_NONE 0
#define SIM_EST_OBSERVER 1
#define SIM_EST_DIFFERENTIATOR 2
#define SIM_MAX_EST 16   /* entries of an estimator's state s */

typedef struct {
  /* the setup: the law and the runs */
  long long law, f32, r, n, n_state, n_p, n_cmd, hold, sub, buf_len, stop_when_lost,
      antiwindup, threads;
  /* the rig loop (sim.run.rig_io.RigLoop; sampled control only) and the plant's p */
  long long n_pp, est, n_q, n_se, volts;  /* n_pp: entries of p_plant and p_flat rows;
                                             est: SIM_EST_*; volts: the clamp is the amplifier's */
  double h, ubar_min, t_tail, settle_tol, gain_s, gain_d;  /* gain_*: delivered / written */
  const double *commands;  /* (2 n + 1, n_cmd): the command at the half steps */
  const double *p_law;     /* (r, n_p) */
  const double *p_plant;   /* (r, n_pp) */
  const double *rig;       /* (r, 9) physical rows with each run's F_min, F_max; NULL: no limits */
  const double *thrust_a;  /* (2, 2) F = A u for the thrust peaks; NULL: none */
  const long long *delay;  /* (r,) samples */
  const double *steps;     /* (r, 3) encoder steps in rad; NULL: ideal sensors */
  const double *q, *p_est; /* (r, n_q), (r, n_pp): the estimator's settings and model */
  const double *tau;       /* (r,) rotor lag in s; NULL: none */
  /* the state of the runs */
  double *x, *s, *frozen;  /* (r, 6), (r, 2), (r, 6) */
  double *buf;             /* (r, buf_len, 2) the computed inputs of the last samples */
  double *u0, *sd;         /* (r, 2): input written (after delay and limits), s_dot */
  double *ui, *ud;         /* (r, 2): what the rotors settle to (gain u0) and deliver (lag) */
  double *s_est;           /* (r, n_se) the estimator's state */
  long long *dead_from;    /* (r,) the first step at which the run is frozen (n + 1: never) */
  /* what sim.run.metrics.Metrics accumulates at every step */
  double *peak_u, *f_range, *peak_phi, *peak_theta, *t_lost, *t_singular;  /* (r,2) (r,4) (r,) */
  long long *why;          /* (r,) lost_why */
  /* what Metrics accumulates at the error samples (Metrics.update, Metrics.guards) */
  const double *ref_s, *cmd_s;   /* (samples, 10), (samples, 6): the commands there */
  const double *p_flat;          /* (r, n_pp): the p of the flat outputs */
  const long long *guard_bits;   /* (3,) the status bits of Metrics.GUARDS */
  double *sq, *last, *settle;    /* (r, 4) */
  double *tail, *tail_sq;        /* (r, 2) */
  double *guard_samples, *guard_on;  /* (r,), (r, 3) */
} SimRun;

typedef SimRun SimSetup;

int sim_law(const SimSetup *m, const double *x, const double *s, const double *c,
            const double *p, double *u, double *sd);
void sim_antiwindup(const SimSetup *m, const double *x, const double *s, const double *c,
                    const double *p, const double *ua, double *sd);
void sim_start(const SimSetup *m, const double *x, const double *c, const double *p, double *s);
int sim_bad(int status);

void sim_sees(SimRun *m, long long r, long long k, double *xm);
void sim_command(const SimRun *m, long long r, double *u);

void sim_check(SimRun *m, long long r, double *x, double t, long long k_next);
void sim_peaks(SimRun *m, long long r, const double *u);
void sim_singular(SimRun *m, long long r, double t);
void sim_sample(SimRun *m, long long r, long long j, long long k, int st);

/* Steps k0..k1-1 of the batch (k0 = 0 checks the initial states first). slot[k - k0]:
   the error-sample index of step k, -1 if none; rec_* (NULL: none) receive the samples
   j0.. of the chunk (rec_u what the rotors deliver, rec_w the input written). Returns
   -1 to go on, the step at which the batch ended (step n, or
   every run frozen; with stop_when_lost every run lost), or -2 when out of memory. */
__attribute__((visibility("default"))) long long sim_advance(
    SimRun *m, long long k0, long long k1, const double *noise, const long long *slot,
    long long j0, double *rec_x, double *rec_u, double *rec_w, double *rec_s,
    long long *rec_status);

#endif
