/* Host entry point of the rig loop's PIL scenario (rig_pil.c). */
extern int pil_run(void);

int main(void) { return pil_run(); }
