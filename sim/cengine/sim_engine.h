/* The simulator's C backend (sim/cengine): the batched fixed-step closed loop of
   sim/run/engine.py, run by run and step by step on the generated C. Every field of
   SimRun is 8 bytes (long long, double or a pointer), so sim/cengine/library.py
   mirrors it with ctypes without padding questions. */
#ifndef SIM_ENGINE_H
#define SIM_ENGINE_H

#define SIM_LAW_TWO_TIMESCALE 0
#define SIM_LAW_PRINTED 1
#define SIM_LAW_BASELINE 2
#define SIM_LAW_DYNEXT 3
#define SIM_LAW_INTEGRAL 4
#define SIM_MAX_P 16

typedef struct {
  /* the setup: the law and the runs */
  long long law, f32, r, n, n_state, n_p, n_cmd, hold, sub, buf_len, stop_when_lost,
      antiwindup, threads;
  double h, ubar_min, t_tail, settle_tol;
  const double *commands;  /* (2 n + 1, n_cmd): the command at the half steps */
  const double *p_law;     /* (r, n_p) */
  const double *p_plant;   /* (r, 9) */
  const double *rig;       /* (r, 9) physical rows with each run's F_min, F_max; NULL: no limits */
  const double *thrust_a;  /* (2, 2) F = A u for the thrust peaks; NULL: none */
  const long long *delay;  /* (r,) samples */
  /* the state of the runs */
  double *x, *s, *frozen;  /* (r, 6), (r, 2), (r, 6) */
  double *buf;             /* (r, buf_len, 2) the computed inputs of the last samples */
  double *u0, *sd;         /* (r, 2): applied input and s_dot of the current step */
  long long *dead_from;    /* (r,) the first step at which the run is frozen (n + 1: never) */
  /* what sim.run.metrics.Metrics accumulates at every step */
  double *peak_u, *f_range, *peak_phi, *peak_theta, *t_lost, *t_singular;  /* (r,2) (r,4) (r,) */
  long long *why;          /* (r,) lost_why */
  /* what Metrics accumulates at the error samples (Metrics.update, Metrics.guards) */
  const double *ref_s, *cmd_s;   /* (samples, 10), (samples, 6): the commands there */
  const double *p_flat;          /* (r, 9): the p of the flat outputs */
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

void sim_check(SimRun *m, long long r, double *x, double t, long long k_next);
void sim_peaks(SimRun *m, long long r, const double *u);
void sim_singular(SimRun *m, long long r, double t);
void sim_sample(SimRun *m, long long r, long long j, long long k, int st);

/* Steps k0..k1-1 of the batch (k0 = 0 checks the initial states first). slot[k - k0]:
   the error-sample index of step k, -1 if none; rec_* (NULL: none) receive the samples
   j0.. of the chunk. Returns -1 to go on, the step at which the batch ended (step n, or
   every run frozen; with stop_when_lost every run lost), or -2 when out of memory. */
__attribute__((visibility("default"))) long long sim_advance(
    SimRun *m, long long k0, long long k1, const double *noise, const long long *slot,
    long long j0, double *rec_x, double *rec_u, double *rec_s, long long *rec_status);

#endif
