/* Board template: the rig loop (rig_loop.h) on an STM32F4 from a basic timer's update
 * interrupt (TIM6 by default), not SysTick (STM32 HAL keeps SysTick for HAL_IncTick).
 * Drop it into an STM32Cube project as firmware/README.md ("On a board")
 * says, and write the five rig_board_* hooks of rig_board.h for your pins.
 *
 * At start: the law's self-test (its golden vectors on this build; -DRIG_BOARD_NO_SELF_TEST
 * leaves it out, and its 15 KB of flash), then rig_start; a failure of either leaves the
 * loop TRIPPED at 0 V.
 *
 * Per tick, in this order: clear the update flag; read the three encoder counters; take
 * the set-point; rig_tick; write the voltages; then, if the update flag is set again,
 * the tick overran its period: rig_overrun. The state decides what else to do:
 *   RUN, HOLD  nothing (a HOLD ends by itself, or becomes a RAMP);
 *   RAMP       the loop lands by itself; tell the operator (rig_board_state_changed);
 *   TRIPPED    V = 0 written; the amplifiers are disabled too, until rig_board_rearm.
 * The loop kicks the watchdog (RIG_WATCHDOG_KICK, rig_config.h) on good ticks only, so a
 * loop that stops running or that never sees a good tick resets the board. */
#include "rig_board.h"

/* The tick timer's input clock (Hz): on an STM32F4 at 168 MHz, APB1 timers run at 84 MHz. */
#ifndef RIG_BOARD_TIM_CLOCK_HZ
#define RIG_BOARD_TIM_CLOCK_HZ 84000000u
#endif
#define RIG_BOARD_PRESCALER 84u         /* 1 MHz timer counts at 84 MHz */
#define RIG_BOARD_PERIOD ((RIG_BOARD_TIM_CLOCK_HZ / RIG_BOARD_PRESCALER) / (uint32_t)RIG_RATE_HZ)

#include "rig_params.h"

static const rig_real P[RIG_NP] = RIG_P_INIT;
static const rig_real PHYS[9] = RIG_PHYS_INIT;
static const rig_real QE[RIG_NQE] = RIG_QE_INIT;
static const rig_real QR[RIG_NQR] = RIG_QR_INIT;

static rig_loop loop;

const rig_loop *rig_board_loop(void) { return &loop; }

static void apply(const rig_real V[2])
{
    rig_board_write_voltages(V);
    rig_board_amplifiers(loop.state != RIG_TRIPPED);
}

uint32_t rig_board_start(void)
{
    uint32_t raw[3];
    rig_real V[2];
    rig_board_read_counters(raw);
    uint32_t st = rig_start(&loop, P, PHYS, QE, QR, raw);
#ifndef RIG_BOARD_NO_SELF_TEST
    /* the law's golden vectors on this build (PFX_f32_self_test.c): a wrong build never flies */
    if (RIG_F(self_test)() != 0) {
        st |= RIG_E_START;
        loop.state = RIG_TRIPPED;
        loop.V[0] = RIG_REAL(0.0);
        loop.V[1] = RIG_REAL(0.0);
    }
#endif
    V[RIG_MOTOR_FRONT] = loop.V[0];
    V[RIG_MOTOR_REAR] = loop.V[1];
    apply(V);
    RIG_BOARD_TIM->PSC = RIG_BOARD_PRESCALER - 1u;
    RIG_BOARD_TIM->ARR = RIG_BOARD_PERIOD - 1u;
    RIG_BOARD_TIM->EGR = TIM_EGR_UG;          /* load PSC and ARR */
    RIG_BOARD_TIM->SR = 0u;
    RIG_BOARD_TIM->DIER = TIM_DIER_UIE;
    NVIC_SetPriority(RIG_BOARD_TIM_IRQn, 1u);  /* above everything but the faults */
    NVIC_EnableIRQ(RIG_BOARD_TIM_IRQn);
    RIG_BOARD_TIM->CR1 = TIM_CR1_CEN;
    return st;
}

uint32_t rig_board_rearm(void)
{
    uint32_t raw[3];
    rig_board_read_counters(raw);
    NVIC_DisableIRQ(RIG_BOARD_TIM_IRQn);      /* not in the middle of a tick */
    const uint32_t st = rig_rearm(&loop, raw);
    NVIC_EnableIRQ(RIG_BOARD_TIM_IRQn);
    rig_board_state_changed(loop.state);
    return st;
}

void RIG_BOARD_TIM_IRQHandler(void)
{
    uint32_t raw[3];
    rig_real sp[2], V[2];
    const rig_state before = loop.state;
    RIG_BOARD_TIM->SR = ~TIM_SR_UIF;          /* clear the update flag first */
    rig_board_read_counters(raw);
    rig_board_setpoint(sp);
    (void)rig_tick(&loop, raw, sp, V);
    apply(V);
    /* the flag set again: the next period began before this tick ended */
    rig_overrun(&loop, (RIG_BOARD_TIM->SR & TIM_SR_UIF) != 0u);
    if (loop.state != before) {
        rig_board_state_changed(loop.state);
    }
}
