/* Stack a controller or plant call really uses on the target, libm included:
 * paint the stack below the caller, make the call, find the deepest word
 * overwritten. Once with a nominal roll angle and once with a huge one, which
 * drives sinf/cosf through their large-argument reduction (the worst case).
 * Prints "STACK controller plant controller_worst plant_worst" in bytes. */
#include <stdint.h>
#include <stdio.h>
#include "heli3dof_f32.h"

#define PAINT 0xA5A5A5A5u
#define DEPTH 1024  /* words probed below the caller's stack pointer */

static const float P[9] = {0.05f, 1.3f, 0.1f, 1.0f, 2.0f, 1.0f, 4.0f, 6.0f, 4.0f};
static const float REF[10] = {0.1f, 0.2f, -0.03f, -0.01f, 0.002f, 0.35f, 0.03f, -0.001f, 0.0f, 0.0f};
static const float U[2] = {1.3f, 0.1f};

__attribute__((noinline)) static unsigned probe(int plant, float phi)
{
    volatile uint32_t *sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    for (int i = 1; i <= DEPTH; ++i)
        sp[-i] = PAINT;
    const float x[6] = {0.1f, 0.2f, 0.3f, 0.01f, phi, 0.05f};
    float out[6];
    if (plant)
        (void)heli3dof_f32_plant(x, U, P, out);
    else
        (void)heli3dof_f32_controller(x, REF, P, out);
    int used = DEPTH;
    while (used > 0 && sp[-used] == PAINT)
        --used;
    return 4u * (unsigned)used;
}

void stack_probe_report(void)
{
    const unsigned c = probe(0, 0.1f), p = probe(1, 0.1f);
    const unsigned cw = probe(0, 1e30f), pw = probe(1, 1e30f);
    printf("STACK %u %u %u %u\n", c, p, cw, pw);
}
