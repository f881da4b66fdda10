# The rig loop (firmware/rig_loop.c) through its line protocol (firmware/rig_protocol.h),
# driven by the simulator's plant (firmware/lockstep.py). Included by the top-level Makefile.
#
#   make firmware-rig        build the host programs (float, double), the unit checks and
#                            the UART target (firmware/Makefile: rig-replay,
#                            rig-replay-double, rig-unit, rig-uart)
#   make firmware-rig-pil    run the fault state's unit checks (rig_unit), then fly the
#                            fault scenarios through the host float program and the target
#                            under QEMU (firmware/run-uart), each judged, the target against
#                            the host; writes $(RIG_BUILD)/lockstep.json
#   make firmware-rig-faults the scenarios on the host into firmware/lockstep.results.json
#                            and firmware/README.md's fault table
#   make firmware-rig-bench  cycles per tick and function, flash and stack at -O0, -Os and
#                            -O2 (firmware/rig_bench.py,
#                            writes firmware/rig-bench.results.json)

RIG_BUILD := $(FW_BUILD)/rig

.PHONY: firmware-rig firmware-rig-pil firmware-rig-faults firmware-rig-bench

firmware-rig:
	$(MAKE) -s -C $(FW_DIR) BUILD=$(abspath $(RIG_BUILD)) GEN=$(abspath $(FW_GEN)) \
	    STD=$(FW_STD) PY=$(if $(wildcard $(FW_PY)),$(abspath $(FW_PY)),$(FW_PY)) \
	    rig-replay rig-replay-double rig-uart rig-unit

firmware-rig-pil: firmware-rig
	$(RIG_BUILD)/rig_unit
	$(FW_PY) $(FW_DIR)/lockstep.py --build $(RIG_BUILD) --json $(RIG_BUILD)/lockstep.json

firmware-rig-faults: firmware-rig
	$(FW_PY) $(FW_DIR)/lockstep.py --build $(RIG_BUILD) --no-target \
	    --json $(FW_DIR)/lockstep.results.json

firmware-rig-bench:
	$(FW_PY) $(FW_DIR)/rig_bench.py --out $(FW_DIR)/rig-bench.results.json
