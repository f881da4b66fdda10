/* Host entry point of the rig loop's PIL scenario (rig_pil.c). */
extern int rig_pil_run(void);

int main(void) { return rig_pil_run(); }
