# The rig loop's line-protocol programs (rig_protocol.h), from this folder:
#
#   make -C firmware rig-replay         build/rig_replay: the loop on the host, the float
#                                       law as on the target, the line protocol on stdin/stdout
#   make -C firmware rig-replay-double  build/rig_replay_double: the same in double (reference)
#   make -C firmware rig-unit           build/rig_unit: unit checks of the fault state (run it)
#   make -C firmware rig-board-check    build/board_check: the board template (board/) off the
#                                       board, against stand-in hooks (run it); also built
#                                       for the Cortex-M4F (build/rig_board_arm.o)
#   make -C firmware rig-uart           build/rig_uart.elf: the loop on the emulated Cortex-M4F
#                                       (mps2-an386), the protocol on UART0 (firmware/run-uart)
#
# BUILD is the output folder (default build/ here); GEN the generated C (default
# ../generated/c); STD the C dialect (c11; gnu11 lets GCC contract to FMA); RIG_CFLAGS
# more flags, e.g. -DRIG_COUNTS_PSI=4096 (rig_config.h).
#
# LAW_DIR=DIR builds the loop for the law `heli3dof-derive [--plant P] [--prefix PFX] --out
# DIR` emitted (its C in DIR/c, its prefix and p), RIG=FILE.toml with a rig file's model,
# physical set and rotor lag (rig_params.py); by default the package's law and the lab rig.
# REFERENCE=NAME=VALUE,... sets the command generator's settings (for the excitation
# schedule: f_psib=2,f_thb=2,rate_psib=1,rate_thb=1). Give BUILD a folder of its own for each.
LAW_DIR ?=
RIG   ?=
REFERENCE ?=
GEN   ?= $(if $(LAW_DIR),$(LAW_DIR)/c,../generated/c)
PFX   := $(patsubst %_f32.h,%,$(notdir $(firstword $(wildcard $(GEN)/*_f32.h))))
BUILD ?= build
CC    ?= cc
ARM   ?= arm-none-eabi-
PY    ?= $(if $(wildcard ../.venv/bin/python),../.venv/bin/python,python3)
RIG_CFLAGS ?=
STD   ?= c11

LOOP   := estimator_init estimator_update reference_update controller voltages \
          inputs_from_voltages lag_command flat_outputs params_check
SRC    := rig_protocol.c rig_loop.c rig_encoder.c rig_excitation.c
HDR    := rig_protocol.h rig_loop.h rig_encoder.h rig_config.h rig_excitation.h $(BUILD)/rig_params.h
# the law's prefix and size of p come first (rig_params.h), before rig_loop.h needs them
LAW_INC := -include $(BUILD)/rig_params.h
F32    := $(LOOP:%=$(GEN)/$(PFX)_f32_%.c)
F64    := $(LOOP:%=$(GEN)/$(PFX)_%.c)
WARN   := -Wall -Wextra -Wconversion -Wdouble-promotion -Werror
MCU    := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16

.PHONY: rig-replay rig-replay-double rig-uart rig-unit rig-board-check board-check-host rig-board-arm
rig-replay: $(BUILD)/rig_replay
rig-replay-double: $(BUILD)/rig_replay_double
rig-uart: $(BUILD)/rig_uart.elf
rig-unit: $(BUILD)/rig_unit
rig-board-check: board-check-host rig-board-arm
board-check-host: $(BUILD)/board_check
rig-board-arm: $(BUILD)/rig_board_arm.o

$(BUILD)/rig_params.h: rig_params.py $(RIG) $(if $(LAW_DIR),$(LAW_DIR)/__init__.py)
	@mkdir -p $(@D)
	$(PY) rig_params.py --out $@ $(if $(LAW_DIR),--law-dir $(LAW_DIR)) $(if $(RIG),--rig $(RIG)) \
	    $(if $(REFERENCE),--reference $(REFERENCE))

$(BUILD)/rig_replay: rig_replay.c $(SRC) $(F32) $(HDR)
	$(CC) -std=$(STD) -O2 $(WARN) $(RIG_CFLAGS) $(LAW_INC) -I. -I$(BUILD) -I$(GEN) $(filter %.c,$^) -lm -o $@

$(BUILD)/rig_replay_double: rig_replay.c $(SRC) $(F64) $(HDR)
	$(CC) -std=c11 -O2 -Wall -Wextra -Werror -DRIG_DOUBLE $(RIG_CFLAGS) $(LAW_INC) -I. -I$(BUILD) -I$(GEN) \
	    $(filter %.c,$^) -lm -o $@

$(BUILD)/rig_unit: rig_unit.c rig_loop.c rig_encoder.c $(F32) $(HDR)
	$(CC) -std=c11 -O2 $(WARN) -DRIG_WIDTH_PSI=32 \
	    '-DRIG_WATCHDOG_KICK()=(void)(++rig_unit_kicks)' '-include' rig_unit.h \
	    $(LAW_INC) -I. -I$(BUILD) -I$(GEN) $(filter %.c,$^) -lm -o $@

BOARD := board/rig_board.c board/rig_board.h board/host/stm32f4xx.h
$(BUILD)/board_check: board/host/board_check.c $(BOARD) rig_loop.c rig_encoder.c \
                      $(wildcard $(GEN)/$(PFX)_f32_*.c) $(HDR)
	$(CC) -std=$(STD) -O2 $(WARN) -Iboard -Iboard/host $(LAW_INC) -I. -I$(BUILD) -I$(GEN) \
	    $(filter %.c,$^) -lm -o $@

$(BUILD)/rig_board_arm.o: $(BOARD) $(HDR)
	$(ARM)gcc $(MCU) -std=$(STD) -O2 $(WARN) -Iboard -Iboard/host $(LAW_INC) -I. -I$(BUILD) -I$(GEN) \
	    -c board/rig_board.c -o $@

$(BUILD)/rig_uart.elf: rig_uart.c rig_timer_lockstep_arm.c startup.c $(SRC) \
                       $(F32) $(HDR) mps2_an386.ld
	$(ARM)gcc $(MCU) -std=$(STD) -O2 -g -Wall -Wextra -ffunction-sections -fdata-sections \
	    $(RIG_CFLAGS) $(LAW_INC) -I. -I$(BUILD) -I$(GEN) -Wl,--gc-sections -T mps2_an386.ld \
	    --specs=rdimon.specs -nostartfiles $(filter %.c,$^) -lm -o $@
