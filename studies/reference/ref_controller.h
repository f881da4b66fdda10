/* Hand-written C99 reference of the heli3dof controller and plant, for tests
 * and as the baseline of the instruction-count benchmark (not generated).
 * Vectors and status bits follow the heli3dof numerical contract:
 *   x[6] = psi, psi_dot, theta, theta_dot, phi, phi_dot
 *   ref[10] = psib_c and derivatives 1..4, thb_c and derivatives 1..4
 *   p[9] = eps, Om2, eps1, k1..k6 ; u[2] = u_s, u_d
 * Return 0, or an OR of the REF_E_* bits below. No heap, no globals. */
#ifndef REF_CONTROLLER_H
#define REF_CONTROLLER_H

#define REF_OK 0
#define REF_E_NONFINITE 1 /* an input is NaN/Inf: outputs 0 (checked first) */
#define REF_E_COS_PHI 2   /* |cos phi| < 1e-2: law evaluated with c_safe */
#define REF_E_THRUST 4    /* thb_c'' + Om2 < 1e-2: law evaluated with a_safe */
#define REF_E_PARAM 8     /* controllers: eps1 <= 0; ref_params_check: eps1 outside [1e-4, 1e4],
                             a gain outside (0, 1e12] or an entry not finite. Outputs 0 */
#define REF_E_OVERFLOW 16 /* result not finite: outputs 0 */

/* The range rule of p (REF_OK or REF_E_PARAM), checked once when p changes; the
   controllers check per call only eps1 > 0 of it. */
int ref_params_check(const double p[9]);
int ref_f32_params_check(const float p[9]);
/* Two-timescale tracking law, paper Eqs. 55-65. */
int ref_controller(const double x[6], const double ref[10], const double p[9], double u[2]);
/* Plant xdot = f(x, u), paper Eqs. 1-3. */
int ref_plant(const double x[6], const double u[2], const double p[9], double xdot[6]);

/* Single-precision versions (float, sinf/cosf, no double promotion). */
int ref_f32_controller(const float x[6], const float ref[10], const float p[9], float u[2]);
int ref_f32_plant(const float x[6], const float u[2], const float p[9], float xdot[6]);

#endif /* REF_CONTROLLER_H */
