/* The thread's last sincos() of trig.h. */
#include "trig.h"

__thread SimTrig sim_trig_last __attribute__((tls_model("initial-exec")));

void sim_trig_update(double a, uint64_t bits)
{
  __builtin_sincos(a, &sim_trig_last.sin, &sim_trig_last.cos);
  sim_trig_last.bits = bits;
  sim_trig_last.have = 1;
}
