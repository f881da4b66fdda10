# Firmware: the generated float controller on an emulated Cortex-M4F (QEMU
# mps2-an386), processor-in-the-loop against the same loop in double on the host.
# Included by the top-level Makefile; paths are relative to the repository root.
#
#   make firmware        build build/firmware/app.elf
#   make firmware-pil    run it under QEMU, compare with the host double loop (the
#                        two-timescale law, then the dynamic extension and the integral law)
#   make firmware-san    the same float loop on the host under ASan + UBSan
#   make firmware-worst  nominal and worst-case cycles per call of the per-tick float
#                        functions under QEMU (studies/bench/m4worst.py, writes
#                        firmware/worst-case.results.json and the README tables)
#   make firmware-size   flash/RAM/stack of controller + plant, no heap, no double;
#                        the same for each comparison controller (dynamic extension
#                        with its start function, integral law) with the plant
#
# FW_GEN selects the directory of the generated C (heli3dof.h, heli3dof_f32.h
# and one source file per function). FW_STD is the C dialect of the ARM builds (c11;
# gnu11 is GCC's GNU mode, where it contracts a * b + c to one FMA by default:
# tests/test_firmware.py and tests/test_firmware_loop.py run both).

FW_GEN     ?= generated/c
FW_BUILD   ?= build/firmware
FW_TIMEOUT ?= 120
FW_ARM     ?= arm-none-eabi-
FW_QEMU    ?= qemu-system-arm
FW_HOSTCC  ?= gcc
FW_STD     ?= c11
FW_PY      ?= $(if $(wildcard $(PY)),$(PY),python3)

FW_DIR    := firmware
FW_MCU    := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
FW_CFLAGS := -std=$(FW_STD) -O2 -g -Wall -Wextra -Wdouble-promotion \
             -ffunction-sections -fdata-sections -fstack-usage -I$(FW_DIR) -I$(FW_GEN)
FW_LDFLAGS := -T $(FW_DIR)/mps2_an386.ld --specs=rdimon.specs -nostartfiles \
              -Wl,--gc-sections -Wl,-Map=$(FW_BUILD)/app.map
FW_SAN    := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer

# The controller and plant: the part a firmware engineer copies.
FW_LAW     := heli3dof_f32_controller heli3dof_f32_plant
FW_LAW_SRC := $(FW_LAW:%=$(FW_GEN)/%.c)
FW_LAW_OBJ := $(FW_LAW:%=$(FW_BUILD)/arm/%.o)
# The comparison controllers (stateful), each reported with the plant.
FW_DYNEXT_OBJ   := $(FW_BUILD)/arm/heli3dof_f32_dynext_controller.o \
                   $(FW_BUILD)/arm/heli3dof_f32_dynext_init.o $(FW_BUILD)/arm/heli3dof_f32_plant.o
FW_INTEGRAL_OBJ := $(FW_BUILD)/arm/heli3dof_f32_integral_controller.o $(FW_BUILD)/arm/heli3dof_f32_plant.o
FW_CMP     := heli3dof_f32_dynext_controller heli3dof_f32_dynext_init heli3dof_f32_integral_controller
# The parameter checks, called once per parameter vector (when it is set).
FW_CHECK   := heli3dof_f32_params_check heli3dof_f32_dynext_params_check \
              heli3dof_f32_integral_params_check
FW_APP_OBJ := $(FW_LAW_OBJ) $(FW_CMP:%=$(FW_BUILD)/arm/%.o) $(FW_CHECK:%=$(FW_BUILD)/arm/%.o) \
              $(FW_BUILD)/arm/heli3dof_f32_flat_outputs.o \
              $(FW_BUILD)/arm/loop.o $(FW_BUILD)/arm/startup.o $(FW_BUILD)/arm/stack_probe.o
FW_DBL_SRC := $(FW_GEN)/heli3dof_controller.c $(FW_GEN)/heli3dof_plant.c \
              $(FW_GEN)/heli3dof_flat_outputs.c $(FW_GEN)/heli3dof_dynext_controller.c \
              $(FW_GEN)/heli3dof_dynext_init.c $(FW_GEN)/heli3dof_integral_controller.c \
              $(FW_GEN)/heli3dof_params_check.c $(FW_GEN)/heli3dof_dynext_params_check.c \
              $(FW_GEN)/heli3dof_integral_params_check.c
FW_SAN_SRC := $(FW_LAW_SRC) $(FW_CMP:%=$(FW_GEN)/%.c) $(FW_CHECK:%=$(FW_GEN)/%.c) \
              $(FW_GEN)/heli3dof_f32_flat_outputs.c
FW_LOOP    := $(FW_DIR)/loop.c $(FW_DIR)/loop.h

.PHONY: firmware firmware-pil firmware-san firmware-size firmware-worst firmware-clean

firmware: $(FW_BUILD)/app.elf

# The generated sources must build warning-free, with no float conversion at all.
$(FW_BUILD)/arm/%.o: $(FW_GEN)/%.c $(FW_GEN)/heli3dof_f32.h
	@mkdir -p $(@D)
	$(FW_ARM)gcc $(FW_MCU) $(FW_CFLAGS) -Werror -Wfloat-conversion -c $< -o $@

$(FW_BUILD)/arm/%.o: $(FW_DIR)/%.c $(FW_DIR)/loop.h $(FW_GEN)/heli3dof_f32.h
	@mkdir -p $(@D)
	$(FW_ARM)gcc $(FW_MCU) $(FW_CFLAGS) -c $< -o $@

$(FW_BUILD)/app.elf: $(FW_APP_OBJ) $(FW_DIR)/mps2_an386.ld
	$(FW_ARM)gcc $(FW_MCU) $(FW_LDFLAGS) $(FW_APP_OBJ) -lm -o $@

# Host reference: the same loop in double.
$(FW_BUILD)/host/pil_double: $(FW_LOOP) $(FW_DIR)/main_host.c $(FW_DBL_SRC) $(FW_GEN)/heli3dof.h
	@mkdir -p $(@D)
	$(FW_HOSTCC) -std=c11 -O2 -Wall -Wextra -DPIL_DOUBLE -I$(FW_DIR) -I$(FW_GEN) \
	    $(FW_DIR)/loop.c $(FW_DIR)/main_host.c $(FW_DBL_SRC) -lm -o $@

# Host float loop under AddressSanitizer + UndefinedBehaviorSanitizer.
$(FW_BUILD)/host/pil_float_san: $(FW_LOOP) $(FW_DIR)/main_host.c $(FW_SAN_SRC) $(FW_GEN)/heli3dof_f32.h
	@mkdir -p $(@D)
	$(FW_HOSTCC) -std=c11 -O1 -g -Wall -Wextra $(FW_SAN) -I$(FW_DIR) -I$(FW_GEN) \
	    $(FW_DIR)/loop.c $(FW_DIR)/main_host.c $(FW_SAN_SRC) -lm -o $@

# QEMU's exit status does not reach the host reliably: pil_compare.py judges
# the run by what it printed (DONE, sample count, status) and reports the
# timeout/exit code when the output is incomplete.
firmware-pil: $(FW_BUILD)/app.elf $(FW_BUILD)/host/pil_double
	$(FW_BUILD)/host/pil_double > $(FW_BUILD)/pil_double.txt
	@t0=$$(date +%s.%N); rc=0; \
	timeout $(FW_TIMEOUT) $(FW_QEMU) -M mps2-an386 -nographic -semihosting \
	    -kernel $(FW_BUILD)/app.elf < /dev/null > $(FW_BUILD)/pil_arm.txt 2>&1 || rc=$$?; \
	t1=$$(date +%s.%N); \
	$(FW_PY) $(FW_DIR)/pil_compare.py --label firmware-pil --run-name qemu \
	    --t0 $$t0 --t1 $$t1 --exit-code $$rc \
	    $(FW_BUILD)/pil_double.txt $(FW_BUILD)/pil_arm.txt

# detect_leaks=0: the law has no heap, and LeakSanitizer needs ptrace, which
# some containers deny; any ASan/UBSan report on stderr fails the comparison.
firmware-san: $(FW_BUILD)/host/pil_float_san $(FW_BUILD)/host/pil_double
	$(FW_BUILD)/host/pil_double > $(FW_BUILD)/pil_double.txt
	@t0=$$(date +%s.%N); rc=0; \
	ASAN_OPTIONS=detect_leaks=0:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
	    $(FW_BUILD)/host/pil_float_san > $(FW_BUILD)/pil_float_san.txt \
	    2> $(FW_BUILD)/pil_float_san.err || rc=$$?; \
	t1=$$(date +%s.%N); \
	cat $(FW_BUILD)/pil_float_san.err; \
	$(FW_PY) $(FW_DIR)/pil_compare.py --label firmware-san --run-name asan+ubsan \
	    --t0 $$t0 --t1 $$t1 --exit-code $$rc --stderr $(FW_BUILD)/pil_float_san.err \
	    $(FW_BUILD)/pil_double.txt $(FW_BUILD)/pil_float_san.txt

firmware-size: $(FW_LAW_OBJ) $(FW_DYNEXT_OBJ) $(FW_INTEGRAL_OBJ)
	$(FW_PY) $(FW_DIR)/size_report.py --tool-prefix $(FW_ARM) $(FW_LAW_OBJ)
	$(FW_PY) $(FW_DIR)/size_report.py --tool-prefix $(FW_ARM) --label firmware-size-dynext $(FW_DYNEXT_OBJ)
	$(FW_PY) $(FW_DIR)/size_report.py --tool-prefix $(FW_ARM) --label firmware-size-integral $(FW_INTEGRAL_OBJ)

firmware-worst:
	$(FW_PY) -m studies.bench.m4worst --out $(FW_DIR)/worst-case.results.json

firmware-clean:
	rm -rf $(FW_BUILD)
