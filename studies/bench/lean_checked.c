/* The limit with every contract check: lean_controller.c's law plus the statuses, NULL,
 * NaN/Inf, parameter-range and overflow handling of heli3dof_controller, hand-written
 * as cheaply as known (lean_checked_body.h). Only for studies/bench/: the benchmark reports the
 * generated controller against it and it against the lean one, so the price of the
 * checks themselves is measured apart from the generator's. */
#include "lean_controller.h"

#include <math.h>
#include <stdint.h>

#include "heli3dof.h"

/* Bit patterns (a union read) and the filter windows as bit-pattern constants, whole
 * binades inside the ranges (constants with zero mantissa bits: short Thumb-2 immediates):
 * eps1 in [2^-13, 2^13): bits(2^-13) and bits(2^13) - bits(2^-13); the gains in
 * [bits(2^39) - 2^(n-2), bits(2^39)), n = 64 or 32. */
static uint64_t bits64(double v)
{
    union { double value; uint64_t bits; } b;
    b.value = v;
    return b.bits;
}

static uint32_t bits32(float v)
{
    union { float value; uint32_t bits; } b;
    b.value = v;
    return b.bits;
}

#define REAL double
#define L(v) v
#define SIN sin
#define COS cos
#define FABS fabs
#define COPYSIGN copysign
#define BITS bits64
#define EPS1_LO UINT64_C(0x3f20000000000000)
#define EPS1_WIDTH UINT64_C(0x1a0000000000000)
#define GAIN_LO UINT64_C(0x260000000000000)
#define GAIN_MASK UINT64_C(0xc000000000000000)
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
#undef BITS
#undef EPS1_LO
#undef EPS1_WIDTH
#undef GAIN_LO
#undef GAIN_MASK
#undef NAME
#undef LAW
#undef SLOW

#define REAL float
#define L(v) v##f
#define SIN sinf
#define COS cosf
#define FABS fabsf
#define COPYSIGN copysignf
#define BITS bits32
#define EPS1_LO UINT32_C(0x39000000)
#define EPS1_WIDTH UINT32_C(0xd000000)
#define GAIN_LO UINT32_C(0x13000000)
#define GAIN_MASK UINT32_C(0xc0000000)
#define NAME lean_checked_f32_controller
#define LAW law32
#define SLOW slow32
#include "lean_checked_body.h"
