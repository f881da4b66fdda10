/* sim_sin, sim_cos (trig.h): libm's sincos() of the argument, the last one kept per thread
   (compared bit for bit, so -0.0 and every NaN are arguments of their own). */
#include <stdint.h>
#include <string.h>

#include "trig.h"

/* initial-exec: the library is loaded once, and its few bytes of thread-local storage
   are then read without a call to __tls_get_addr. */
#define LOCAL static __thread __attribute__((tls_model("initial-exec")))

LOCAL int have;  /* a sincos() was done in this thread */
LOCAL uint64_t last_bits;
LOCAL double last_sin, last_cos;

static void update(double a)
{
  uint64_t bits;
  memcpy(&bits, &a, sizeof bits);
  if (!have || bits != last_bits) {
    __builtin_sincos(a, &last_sin, &last_cos);
    last_bits = bits;
    have = 1;
  }
}

double sim_sin(double a)
{
  update(a);
  return last_sin;
}

double sim_cos(double a)
{
  update(a);
  return last_cos;
}
