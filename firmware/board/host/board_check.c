/* The board template (rig_board.c) run off the board against stand-in hooks: the tick
 * timer's setup, the order of a tick, the state changes of a garbage encoder, an overrun
 * run and a re-arm. `make -C firmware rig-board-check` builds it; tests/test_firmware_loop.py
 * runs it. Prints "board-check: ok" or one line per failed check; exit status 0 or 1. */
#include <stdio.h>
#include "rig_board.h"

TIM_TypeDef board_tim6;
int board_irq_enabled;
static uint32_t counters[3] = {1000u, 2000u, 3000u};
static rig_real written[2];
static int amplifiers = -1, overrun_next, changes[4], failures;

void NVIC_EnableIRQ(IRQn_Type irq) { board_irq_enabled = (irq == TIM6_DAC_IRQn); }
void NVIC_DisableIRQ(IRQn_Type irq) { (void)irq; board_irq_enabled = 0; }
void NVIC_SetPriority(IRQn_Type irq, uint32_t priority) { (void)irq; (void)priority; }

void rig_board_read_counters(uint32_t raw[3])
{
    for (int i = 0; i < 3; ++i) {
        raw[i] = counters[i];
    }
}
void rig_board_setpoint(rig_real sp[2])
{
    sp[0] = 0.0f;
    sp[1] = 0.0f;
}
void rig_board_write_voltages(const rig_real V[2])
{
    written[0] = V[0];
    written[1] = V[1];
    if (overrun_next) {
        board_tim6.SR |= TIM_SR_UIF;     /* the next period began during this tick */
    }
}
void rig_board_amplifiers(int on) { amplifiers = on; }
void rig_board_state_changed(rig_state state) { changes[state]++; }

static void check(int ok, const char *what)
{
    if (!ok) {
        printf("board-check FAIL %s\n", what);
        failures++;
    }
}

static void ticks(int n)
{
    for (int k = 0; k < n; ++k) {
        board_tim6.SR |= TIM_SR_UIF;     /* the update event */
        TIM6_DAC_IRQHandler();
    }
}

int main(void)
{
    check(rig_board_start() == 0u, "started");
    check(board_tim6.PSC == 83u && board_tim6.ARR == 84000000u / 84u / RIG_RATE_HZ - 1u
          && board_tim6.DIER == TIM_DIER_UIE && board_tim6.CR1 == TIM_CR1_CEN
          && board_irq_enabled, "the tick timer at RIG_RATE_HZ from the 84 MHz clock");
    check(amplifiers == 1 && written[0] > 0.0f, "hover voltages and amplifiers on at the start");
    ticks(100);
    check(rig_board_loop()->state == RIG_RUN && rig_board_loop()->ticks == 100u
          && (board_tim6.SR & TIM_SR_UIF) == 0u, "100 ticks, each clearing its flag");
    counters[2] = 40000u;                /* a garbage roll register */
    ticks(RIG_HOLD_MAX_TICKS + RIG_RAMP_TICKS);
    check(changes[RIG_HOLD] == 1 && changes[RIG_RAMP] == 1 && changes[RIG_TRIPPED] == 1
          && rig_board_loop()->state == RIG_TRIPPED, "HOLD, RAMP, TRIPPED, each reported once");
    check(written[0] == 0.0f && written[1] == 0.0f && amplifiers == 0,
          "TRIPPED: V = 0 and the amplifiers off");
    counters[2] = 3000u;
    check(rig_board_rearm() == 0u && board_irq_enabled && changes[RIG_RUN] == 1, "re-armed");
    ticks(1);
    check(amplifiers == 1 && rig_board_loop()->state == RIG_RUN, "flying again after the re-arm");
    overrun_next = 1;
    ticks(RIG_OVERRUN_MAX);
    check(rig_board_loop()->state == RIG_RAMP && rig_board_loop()->overruns == RIG_OVERRUN_MAX,
          "RIG_OVERRUN_MAX overruns in a row: the ramp");
    printf(failures == 0 ? "board-check: ok\n" : "board-check: %d failure(s)\n", failures);
    return failures == 0 ? 0 : 1;
}
