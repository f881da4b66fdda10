/* Host entry point of the closed loop (double reference, or float under sanitizers).
 * The parameter vectors are checked once, before the loop runs; a refused one ends the
 * program with exit status 2 and one line naming the check. */
#include <stdio.h>
#include "loop.h"

int main(void)
{
    const int params = pil_params_check();
    if (params != 0) {
        fprintf(stderr, "pil: a parameter vector fails its params_check (status %d)\n", params);
        return 2;
    }
    return pil_run() == 0 ? 0 : 1;
}
