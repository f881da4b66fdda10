/* The watchdog-kick counter of rig_unit.c (included first into every file of that build). */
extern unsigned long rig_unit_kicks;
