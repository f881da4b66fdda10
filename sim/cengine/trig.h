/* Included before every source of the C backend's library (gcc -include): the generated
   double code's sin() and cos() go to sim_sin() and sim_cos() (trig.c), which return
   libm's sincos() of the argument and keep the last one per thread. The law and the
   plant evaluated at the same state (every RK4 stage) share one sincos() of the roll
   angle; every value is libm's, so the results are those of the plain build. */
#ifndef SIM_TRIG_H
#define SIM_TRIG_H
#include <math.h>

double sim_sin(double a);
double sim_cos(double a);

#define sin(a) sim_sin(a)
#define cos(a) sim_cos(a)
#endif
