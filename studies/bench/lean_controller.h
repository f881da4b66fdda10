/* Lean hand-written controller: the benchmark's limit row (studies/bench/lean_controller.c). */
#ifndef LEAN_CONTROLLER_H
#define LEAN_CONTROLLER_H

int lean_controller(const double x[6], const double ref[10], const double p[9], double u[2]);
int lean_f32_controller(const float x[6], const float ref[10], const float p[9], float u[2]);

/* The same law with every contract check (studies/bench/lean_checked.c): statuses as heli3dof.h. */
int lean_checked_controller(const double x[6], const double ref[10], const double p[9], double u[2]);
int lean_checked_f32_controller(const float x[6], const float ref[10], const float p[9], float u[2]);

#endif /* LEAN_CONTROLLER_H */
