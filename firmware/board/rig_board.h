/* Board template of the rig loop (rig_board.c): what the board provides (the rig_board_*
 * hooks, written for its pins) and what it calls (rig_board_start, rig_board_rearm). */
#ifndef RIG_BOARD_H
#define RIG_BOARD_H

#include <stdint.h>
#include "stm32f4xx.h"   /* the CMSIS device header of the STM32Cube project */
#include "rig_loop.h"

#ifndef RIG_BOARD_TIM
#define RIG_BOARD_TIM TIM6             /* the tick timer: a basic timer of APB1 */
#define RIG_BOARD_TIM_IRQn TIM6_DAC_IRQn
#define RIG_BOARD_TIM_IRQHandler TIM6_DAC_IRQHandler
#endif

/* Hooks, provided by the board: */
/* The three encoder counter registers now, e.g. raw[0] = TIM2->CNT (travel), raw[1] =
 * TIM3->CNT (elevation), raw[2] = TIM4->CNT (roll), in encoder mode (rig_config.h's widths). */
void rig_board_read_counters(uint32_t raw[3]);
/* The set-point (psib, thb) in rad, e.g. from a buffer the UART's receive interrupt
 * fills; NaN when there is none (the loop keeps its last valid one). */
void rig_board_setpoint(rig_real sp[2]);
/* The two voltages (channel order: rig_config.h's RIG_MOTOR_FRONT), e.g. as PWM duty
 * cycles or DAC codes for the amplifiers. */
void rig_board_write_voltages(const rig_real V[2]);
/* The amplifiers' enable pin: off while TRIPPED. */
void rig_board_amplifiers(int on);
/* Called from the tick when the loop's state changed (a LED, a message to the operator). */
void rig_board_state_changed(rig_state state);

/* Called by the board: */
/* Once, after the clocks, encoder timers and outputs are set up and the rig rests on its
 * stop: zeroes the counts, starts the loop and its tick timer. 0, or the refusing status
 * (the loop TRIPPED, V = 0). */
uint32_t rig_board_start(void);
/* Re-arms a TRIPPED loop on the counters read now (an operator's button; the rig at rest). */
uint32_t rig_board_rearm(void);
/* The loop, for its counters and state (read-only). */
const rig_loop *rig_board_loop(void);
/* The tick: the tick timer's update interrupt (the vector table's entry; not called by
 * the board's code). */
void RIG_BOARD_TIM_IRQHandler(void);

#endif
