/* The rig's configuration: one header, the lab rig's values as the defaults. Every entry
 * may be set on the compiler's command line (-DRIG_COUNTS_PSI=4096) or by a header the
 * build includes first (-include my_rig.h); `rig_replay --print-config` prints them.
 *
 * Axes are in the order of y: travel (psi), elevation (theta), pitch/roll (phi). */
#ifndef RIG_CONFIG_H
#define RIG_CONFIG_H

/* The tick rate (Hz): the estimator's and command generator's dt is 1 / RIG_RATE_HZ. */
#ifndef RIG_RATE_HZ
#define RIG_RATE_HZ 1000
#endif

/* Counts per revolution of each encoder (quadrature counts, after the x4 decoding). */
#ifndef RIG_COUNTS_PSI
#define RIG_COUNTS_PSI 8192
#endif
#ifndef RIG_COUNTS_THETA
#define RIG_COUNTS_THETA 4096
#endif
#ifndef RIG_COUNTS_PHI
#define RIG_COUNTS_PHI 4096
#endif

/* Width of each hardware counter register in bits (1..32): the raw value wraps modulo
 * 2^width and is extended by its difference from the previous read (rig_encoder.c), so
 * a wrap is not a fault. 16 is an STM32 encoder-mode timer; TIM2 and TIM5 are 32. */
#ifndef RIG_WIDTH_PSI
#define RIG_WIDTH_PSI 16
#endif
#ifndef RIG_WIDTH_THETA
#define RIG_WIDTH_THETA 16
#endif
#ifndef RIG_WIDTH_PHI
#define RIG_WIDTH_PHI 16
#endif

/* Direction of each counter (+1: counting up is a positive angle, -1: the reverse). */
#ifndef RIG_DIR_PSI
#define RIG_DIR_PSI 1
#endif
#ifndef RIG_DIR_THETA
#define RIG_DIR_THETA 1
#endif
#ifndef RIG_DIR_PHI
#define RIG_DIR_PHI 1
#endif

/* The elevation at the start, when the counters are zeroed (rad): the rest angle of a rig
 * that starts on its stop; travel and roll are taken as 0 there. */
#ifndef RIG_THETA_REST
#define RIG_THETA_REST 0.0
#endif

/* Motor index: the output channel of the front rotor (V1 of the law, 0 or 1); the rear
 * rotor gets the other one. */
#ifndef RIG_MOTOR_FRONT
#define RIG_MOTOR_FRONT 0
#endif
#if RIG_MOTOR_FRONT == 0
#define RIG_MOTOR_REAR 1
#else
#define RIG_MOTOR_REAR 0
#endif

/* Plausible measurements. Range (rad): |psi| <= RIG_PSI_MAX, theta in
 * [RIG_THETA_MIN, RIG_THETA_MAX] (the stops, with a margin), |phi| <= RIG_PHI_MAX. Jump:
 * an axis may move at most its largest plausible rate (rad/s) times the time since its
 * last accepted reading, plus RIG_JUMP_SLACK counts (quantization and a read between two
 * edges). A reading that fails either is rejected and the tick runs on the estimator's
 * prediction for that axis. */
#ifndef RIG_PSI_MAX
#define RIG_PSI_MAX 50.0
#endif
#ifndef RIG_THETA_MIN
#define RIG_THETA_MIN (-1.2)
#endif
#ifndef RIG_THETA_MAX
#define RIG_THETA_MAX 1.2
#endif
#ifndef RIG_PHI_MAX
#define RIG_PHI_MAX 1.4
#endif
#ifndef RIG_RATE_MAX_PSI
#define RIG_RATE_MAX_PSI 6.0
#endif
#ifndef RIG_RATE_MAX_THETA
#define RIG_RATE_MAX_THETA 6.0
#endif
#ifndef RIG_RATE_MAX_PHI
#define RIG_RATE_MAX_PHI 12.0
#endif
#ifndef RIG_JUMP_SLACK
#define RIG_JUMP_SLACK 2
#endif

/* Valid set-points (rad): |psib_sp| <= RIG_PSI_MAX, thb_sp within the command
 * generator's [thb_min, thb_max]; anything else (NaN included) keeps the last valid one. */

/* Fault timing (ticks): a hold (ticks without a valid measurement or command) lasts at
 * most RIG_HOLD_MAX_TICKS, then the voltages ramp to 0 V over RIG_RAMP_TICKS and the loop
 * latches TRIPPED; RIG_OVERRUN_MAX overruns in a row start the same ramp. */
#ifndef RIG_HOLD_MAX_TICKS
#define RIG_HOLD_MAX_TICKS 50
#endif
#ifndef RIG_RAMP_TICKS
#define RIG_RAMP_TICKS 1000
#endif
#ifndef RIG_OVERRUN_MAX
#define RIG_OVERRUN_MAX 3
#endif

/* Called once per good tick (state RUN): the board's watchdog refresh. */
#ifndef RIG_WATCHDOG_KICK
#define RIG_WATCHDOG_KICK() ((void)0)
#endif

#endif
