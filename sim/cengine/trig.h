/* Included before every source of the C backend's library (gcc -include): the generated
   double code's sin() and cos() go to sim_sin() and sim_cos(), which return libm's
   sincos() of the argument and keep the last one per thread (trig.c), compared bit for
   bit (so -0.0 and every NaN are arguments of their own). The law and the plant
   evaluated at the same state (every RK4 stage) share one sincos() of the roll angle;
   every value is libm's, so the results are those of the plain build. */
#ifndef SIM_TRIG_H
#define SIM_TRIG_H
#include <math.h>
#include <stdint.h>
#include <string.h>

typedef struct {
  int have;            /* a sincos() was done in this thread */
  uint64_t bits;       /* of its argument */
  double sin, cos;
} SimTrig;

/* initial-exec: the library is loaded once, and its few bytes of thread-local storage
   are then read without a call to __tls_get_addr. */
extern __thread SimTrig sim_trig_last __attribute__((tls_model("initial-exec")));

void sim_trig_update(double a, uint64_t bits);

static inline const SimTrig *sim_trig(double a)
{
  uint64_t bits;
  memcpy(&bits, &a, sizeof bits);
  if (!sim_trig_last.have || bits != sim_trig_last.bits) sim_trig_update(a, bits);
  return &sim_trig_last;
}

static inline double sim_sin(double a)
{
  return sim_trig(a)->sin;
}

static inline double sim_cos(double a)
{
  return sim_trig(a)->cos;
}

#define sin(a) sim_sin(a)
#define cos(a) sim_cos(a)
#endif
