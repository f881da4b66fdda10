# The rig loop (firmware/rig_loop.c): encoder counts -> estimator -> command generator
# -> controller -> voltages, driven by SysTick at 1 kHz on the emulated mps2-an386,
# the plant in double beside it (firmware/rig_pil.c). Included by the top-level Makefile.
#
#   make firmware-rig        build build/firmware/rig/rig.elf and the host double build
#   make firmware-rig-pil    run both, compare (firmware/rig_compare.py); RIG_DOUBLE_TXT=file
#                            compares the target with that host run instead (another
#                            build's, e.g. FW_STD=gnu11 against the ISO build's double run)
#   make firmware-rig-bench  cycles per tick, flash and stack (firmware/rig_bench.py,
#                            writes firmware/rig-bench.results.json)

RIG_BUILD := $(FW_BUILD)/rig
RIG_LOOP  := estimator_init estimator_update reference_update controller voltages \
             inputs_from_voltages flat_outputs params_check
RIG_F32   := $(RIG_LOOP:%=$(FW_GEN)/heli3dof_f32_%.c)
RIG_DBL   := $(RIG_LOOP:%=$(FW_GEN)/heli3dof_%.c) $(FW_GEN)/heli3dof_plant.c
RIG_PLANT := $(FW_GEN)/heli3dof_plant.c $(FW_GEN)/heli3dof_inputs_from_voltages.c
RIG_HDR   := $(FW_DIR)/rig_loop.h $(FW_DIR)/rig_timer.h
RIG_ICOUNT := -icount shift=0,sleep=off
RIG_DOUBLE_TXT ?= $(RIG_BUILD)/double.txt

.PHONY: firmware-rig firmware-rig-pil firmware-rig-bench

firmware-rig: $(RIG_BUILD)/rig.elf $(RIG_BUILD)/rig_double

$(RIG_BUILD)/rig.elf: $(FW_DIR)/rig_loop.c $(FW_DIR)/rig_pil.c $(FW_DIR)/rig_timer_arm.c \
                      $(FW_DIR)/startup.c $(RIG_F32) $(RIG_PLANT) $(RIG_HDR)
	@mkdir -p $(@D)
	$(FW_ARM)gcc $(FW_MCU) $(FW_CFLAGS) -Wl,--gc-sections -T $(FW_DIR)/mps2_an386.ld \
	    --specs=rdimon.specs -nostartfiles $(filter %.c,$^) -lm -o $@

$(RIG_BUILD)/rig_double: $(FW_DIR)/rig_loop.c $(FW_DIR)/rig_pil.c $(FW_DIR)/rig_timer_host.c \
                         $(FW_DIR)/rig_main_host.c $(RIG_DBL) $(RIG_PLANT) $(RIG_HDR)
	@mkdir -p $(@D)
	$(FW_HOSTCC) -std=c11 -O2 -Wall -Wextra -DRIG_DOUBLE -I$(FW_DIR) -I$(FW_GEN) \
	    $(sort $(filter %.c,$^)) -lm -o $@

$(RIG_BUILD)/double.txt: $(RIG_BUILD)/rig_double
	$(RIG_BUILD)/rig_double > $@.part && mv $@.part $@

firmware-rig-pil: $(RIG_BUILD)/rig.elf $(RIG_DOUBLE_TXT)
	timeout $(FW_TIMEOUT) $(FW_QEMU) -M mps2-an386 -nographic -semihosting $(RIG_ICOUNT) \
	    -kernel $(RIG_BUILD)/rig.elf < /dev/null > $(RIG_BUILD)/arm.txt 2>&1 || true
	$(FW_PY) $(FW_DIR)/rig_compare.py $(RIG_DOUBLE_TXT) $(RIG_BUILD)/arm.txt

firmware-rig-bench:
	$(FW_PY) $(FW_DIR)/rig_bench.py --out $(FW_DIR)/rig-bench.results.json
