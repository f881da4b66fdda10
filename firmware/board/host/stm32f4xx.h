/* A stand-in for the CMSIS device header, with the few names rig_board.c uses, for
 * checking the board template off the board (board_check.c): the timer is a plain struct
 * and the NVIC calls are recorded. A real project includes ST's stm32f4xx.h instead. */
#ifndef STM32F4XX_H
#define STM32F4XX_H

#include <stdint.h>

typedef struct {
    volatile uint32_t CR1, DIER, SR, EGR, PSC, ARR;
} TIM_TypeDef;
typedef enum { TIM6_DAC_IRQn = 54 } IRQn_Type;

extern TIM_TypeDef board_tim6;
extern int board_irq_enabled;
#define TIM6 (&board_tim6)
#define TIM_CR1_CEN 1u
#define TIM_DIER_UIE 1u
#define TIM_SR_UIF 1u
#define TIM_EGR_UG 1u

void NVIC_EnableIRQ(IRQn_Type irq);
void NVIC_DisableIRQ(IRQn_Type irq);
void NVIC_SetPriority(IRQn_Type irq, uint32_t priority);

#endif
