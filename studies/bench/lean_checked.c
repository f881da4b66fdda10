/* The limit with every per-call contract check: lean_controller.c's law plus the statuses,
 * NULL, NaN/Inf, eps1 > 0 and overflow handling of heli3dof_controller (the range rule
 * is heli3dof_params_check's, checked once when p changes), hand-written
 * as cheaply as known (lean_checked_body.h). Only for studies/bench/: the benchmark reports the
 * generated controller against it and it against the lean one, so the price of the
 * checks themselves is measured apart from the generator's. */
#include "lean_controller.h"

#include <math.h>

#include "heli3dof.h"

#define REAL double
#define L(v) v
#define SIN sin
#define COS cos
#define FABS fabs
#define COPYSIGN copysign
#define NAME lean_checked_controller
#define LAW law64
#define SLOW slow64
#include "lean_checked_body.h"
#undef REAL
#undef L
#undef SIN
#undef COS
#undef FABS
#undef COPYSIGN
#undef NAME
#undef LAW
#undef SLOW

#define REAL float
#define L(v) v##f
#define SIN sinf
#define COS cosf
#define FABS fabsf
#define COPYSIGN copysignf
#define NAME lean_checked_f32_controller
#define LAW law32
#define SLOW slow32
#include "lean_checked_body.h"
