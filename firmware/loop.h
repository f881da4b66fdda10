/* Precision layer of the closed-loop scenario in loop.c.
 *
 * loop.c is compiled three ways from this one source:
 *   - float on the Cortex-M4F (PIL), calling heli3dof_f32_* from heli3dof_f32.h;
 *   - float on the host under AddressSanitizer + UndefinedBehaviorSanitizer;
 *   - double on the host (-DPIL_DOUBLE), calling heli3dof_* from heli3dof.h:
 *     the reference the float runs are compared with (pil_compare.py).
 */
#ifndef PIL_LOOP_H
#define PIL_LOOP_H

#include <math.h>

#ifdef PIL_DOUBLE
#include "heli3dof.h"
typedef double real;
#define R(c) c
#define R_SIN sin
#define R_COS cos
#define PIL_CONTROLLER heli3dof_controller
#define PIL_PARAMS_CHECK heli3dof_params_check
#define PIL_DYNEXT_PARAMS_CHECK heli3dof_dynext_params_check
#define PIL_INTEGRAL_PARAMS_CHECK heli3dof_integral_params_check
#define PIL_DYNEXT heli3dof_dynext_controller
#define PIL_DYNEXT_INIT heli3dof_dynext_init
#define PIL_INTEGRAL heli3dof_integral_controller
#define PIL_PLANT heli3dof_plant
#define PIL_FLAT_OUTPUTS heli3dof_flat_outputs
#define PIL_PRECISION "double"
#else
#include "heli3dof_f32.h"
typedef float real;
#define R(c) c##f
#define R_SIN sinf
#define R_COS cosf
#define PIL_CONTROLLER heli3dof_f32_controller
#define PIL_PARAMS_CHECK heli3dof_f32_params_check
#define PIL_DYNEXT_PARAMS_CHECK heli3dof_f32_dynext_params_check
#define PIL_INTEGRAL_PARAMS_CHECK heli3dof_f32_integral_params_check
#define PIL_DYNEXT heli3dof_f32_dynext_controller
#define PIL_DYNEXT_INIT heli3dof_f32_dynext_init
#define PIL_INTEGRAL heli3dof_f32_integral_controller
#define PIL_PLANT heli3dof_f32_plant
#define PIL_FLAT_OUTPUTS heli3dof_f32_flat_outputs
#define PIL_PRECISION "float"
#endif

/* The params_check of every parameter vector the scenario uses (each law's family):
 * 0, or the OR of their statuses. Parameters are checked once, when they are set: the
 * laws check per call only what protects that call (DESIGN.md). */
int pil_params_check(void);

/* Runs the whole scenario and prints its samples on stdout; returns the OR
 * of every status the controller and plant returned (0 when all were OK).
 * A law whose parameters its params_check refuses is not run ("REFUSED name status"
 * instead of its samples; its status is in the result). */
int pil_run(void);

#endif
