# cross/cross.mk - the runtime on constrained devices (issue 6), included
# by the top Makefile.
#
#   make cross              runtime/*.c for Cortex-M4, Cortex-M0, aarch64
#                           (-mgeneral-regs-only), arm32 and big-endian
#                           powerpc; .text/.data/.bss per feature and per
#                           target, and the Cortex-M4/M0 --gc-sections links
#                           (tools/cross_sizes.sh)
#   make stack-report       worst-case stack of every public entry point on
#                           Cortex-M4 (tools/stack_report.sh)
#   make ram-report         RAM of typical configurations (tools/ram_report.c,
#                           run on the host and as Cortex-M4 code)
#   make test-bigendian     conformance suite and runtime checks under
#                           qemu-ppc, compared with the host bit for bit
#   make examples-cortex-m4 examples/embedded_view for Cortex-M4 (newlib
#                           nano + nosys, and a build run under qemu-arm)
#   make examples-host      the same example for this machine, run
#   make test-cross         all of the above with their targets checked;
#                           part of `make test` when the tools are there
#
# No zstd on these targets: the runtime is built with -DPTLF_NO_ZSTD.

CROSS_B := $(B)/cross
CROSS_RT_FLAGS := $(RT_WARN) -DPTLF_NO_ZSTD -ffunction-sections -fdata-sections -fstack-usage -Iruntime
CROSS_TARGETS := cortex-m4 cortex-m0 aarch64 arm32 ppc

XCC_cortex-m4 := arm-none-eabi-gcc
XFL_cortex-m4 := -mcpu=cortex-m4 -mthumb -mfloat-abi=soft -Os
XCC_cortex-m0 := arm-none-eabi-gcc
XFL_cortex-m0 := -mcpu=cortex-m0 -mthumb -Os
# The Linux targets without PIE (whose GOT would count as .data) and
# without unwind tables (.eh_frame would count as .text), as a bare-metal
# build of them would be.
XLINUX := -fno-pie -fno-asynchronous-unwind-tables
XCC_aarch64 := aarch64-linux-gnu-gcc
XFL_aarch64 := -mgeneral-regs-only -Os $(XLINUX)
XCC_arm32 := arm-linux-gnueabihf-gcc
XFL_arm32 := -Os $(XLINUX)
XCC_ppc := powerpc-linux-gnu-gcc
XFL_ppc := -Os $(XLINUX)

# The programs that run under qemu-user: Linux targets, linked static.
QEMU_arm32 := qemu-arm
QEMU_ppc := qemu-ppc
QEMU_aarch64 := qemu-aarch64
# Cortex-M4 code runs under qemu-arm in Thumb state on its A-profile core
# (user mode has no M-profile exception model); I/O by semihosting.
QEMU_M4 := qemu-arm -cpu max

CROSS_TOOLS := arm-none-eabi-gcc aarch64-linux-gnu-gcc arm-linux-gnueabihf-gcc powerpc-linux-gnu-gcc qemu-ppc qemu-arm
CROSS_HOST_FLAGS := -std=c11 -D_DEFAULT_SOURCE -Wall -Wextra -Werror -O1 -g -Iruntime

# Runtime objects per target: $(CROSS_B)/<target>/rt/<file>.o, with .su
# (stack per function) and .ci (call graph) files beside them.
define cross_target
$(CROSS_B)/$(1)/rt/%.o: runtime/%.c $(RT_HDR)
	@mkdir -p $$(dir $$@)
	$(XCC_$(1)) $(XFL_$(1)) $(CROSS_RT_FLAGS) -fcallgraph-info=su -c $$< -o $$@
CROSS_RT_$(1) := $(RT_SRC:runtime/%.c=$(CROSS_B)/$(1)/rt/%.o)
CROSS_ALL_RT += $$(CROSS_RT_$(1))
endef
$(foreach t,$(CROSS_TARGETS),$(eval $(call cross_target,$(t))))

# The paper-only device build: Cortex-M4 objects with -DPTLF_MODEL=0
# (profile 3 refused on open, R10a), for the paper-only viewer link.
$(CROSS_B)/cortex-m4-nomodel/rt/%.o: runtime/%.c $(RT_HDR)
	@mkdir -p $(dir $@)
	$(XCC_cortex-m4) $(XFL_cortex-m4) $(CROSS_RT_FLAGS) -DPTLF_MODEL=0 -DPTLF_IMAGE_MODEL=0 -c $< -o $@
CROSS_RT_cortex-m4-nomodel := $(RT_SRC:runtime/%.c=$(CROSS_B)/cortex-m4-nomodel/rt/%.o)
CROSS_ALL_RT += $(CROSS_RT_cortex-m4-nomodel)

# The profile 3 device build: Cortex-M4 objects with -DPTLF_IMAGE_MODEL=0
# (profile 4 refused on open, R10a), for the viewer_model link; the
# default objects (both models) make the viewer_image link.
$(CROSS_B)/cortex-m4-noimage/rt/%.o: runtime/%.c $(RT_HDR)
	@mkdir -p $(dir $@)
	$(XCC_cortex-m4) $(XFL_cortex-m4) $(CROSS_RT_FLAGS) -DPTLF_IMAGE_MODEL=0 -c $< -o $@
CROSS_RT_cortex-m4-noimage := $(RT_SRC:runtime/%.c=$(CROSS_B)/cortex-m4-noimage/rt/%.o)
CROSS_ALL_RT += $(CROSS_RT_cortex-m4-noimage)

# Bare-metal links with --gc-sections against libgcc only: what a device
# carries, and which helpers (64-bit division, soft float) get pulled in.
# full: every public function; viewer: decode + relight + render as
# examples/embedded_view.c uses them, paper-only (-DPTLF_MODEL=0 objects:
# argument 4); viewer_model: the same with profile 3 (PTLF_MODEL=1,
# PTLF_IMAGE_MODEL=0 objects); viewer_image: with profiles 3 and 4 (the
# default objects: -DLINK_IMAGE relights a profile 4 file too).
define cross_link
$(CROSS_B)/$(1)/link_$(2).elf: cross/link_main.c $$(CROSS_RT_$(4))
	$(XCC_$(1)) $(XFL_$(1)) -std=c99 -Wall -Wextra -Werror -ffunction-sections -fdata-sections $(3) -Iruntime \
	    -nostartfiles -nostdlib -Wl,--gc-sections -Wl,--entry=_start -Wl,-Map=$$(@:.elf=.map) \
	    -o $$@ cross/link_main.c $$(CROSS_RT_$(4)) -lgcc
CROSS_LINKS += $(CROSS_B)/$(1)/link_$(2).elf
endef
$(eval $(call cross_link,cortex-m4,full,,cortex-m4))
$(eval $(call cross_link,cortex-m4,viewer,-DLINK_VIEWER -DPTLF_MODEL=0 -DPTLF_IMAGE_MODEL=0,cortex-m4-nomodel))
$(eval $(call cross_link,cortex-m4,viewer_model,-DLINK_VIEWER -DLINK_MODEL -DPTLF_IMAGE_MODEL=0,cortex-m4-noimage))
$(eval $(call cross_link,cortex-m4,viewer_image,-DLINK_VIEWER -DLINK_MODEL -DLINK_IMAGE,cortex-m4))
$(eval $(call cross_link,cortex-m0,full,,cortex-m0))
$(eval $(call cross_link,cortex-m0,viewer,-DLINK_VIEWER,cortex-m0))

.PHONY: cross cross-build stack-report ram-report test-bigendian test-cross \
        examples-cortex-m4 examples-host cross-check-tools

cross-build: $(CROSS_ALL_RT) $(CROSS_LINKS)

cross: deps
	@$(MAKE) --no-print-directory cross-build
	@sh tools/cross_sizes.sh $(CROSS_B)

stack-report: $(CROSS_RT_cortex-m4) $(CROSS_B)/cortex-m4/link_full.elf
	@sh tools/stack_report.sh $(CROSS_B)/cortex-m4

# The same for this machine's own build (gcc, RT_CFLAGS, zstd glue in): x86-64
# frames are larger (SIMD spills, 32-byte alignment); part of
# test-runtime-promises, so a frame that grows is caught on every machine.
$(CROSS_B)/host/rt/%.o: runtime/%.c $(RT_HDR)
	@mkdir -p $(dir $@)
	gcc $(RT_CFLAGS) -fstack-usage -fcallgraph-info=su -c $< -o $@
CROSS_RT_host := $(RT_SRC:runtime/%.c=$(CROSS_B)/host/rt/%.o)
.PHONY: stack-report-host
stack-report-host: $(CROSS_RT_host)
	@sh tools/stack_report.sh --host --check $(CROSS_B)/host

# ---- test programs for the Linux cross targets (static, no zstd) ----

# 64-bit file offsets: a 32-bit guest's readdir fails (EOVERFLOW) on the
# host's 64-bit directory cookies otherwise.
define cross_prog
$(CROSS_B)/$(1)/conformance_runner: tests/conformance_runner.c tests/memory_source.h $$(CROSS_RT_$(1))
	$(XCC_$(1)) $(XFL_$(1)) $(CROSS_HOST_FLAGS) -D_FILE_OFFSET_BITS=64 -DPTLF_NO_ZSTD -static -o $$@ $$(filter-out %.h,$$^)
$(CROSS_B)/$(1)/runtime_check: cross/runtime_check.c tests/memory_source.h $$(CROSS_RT_$(1))
	$(XCC_$(1)) $(XFL_$(1)) $(CROSS_HOST_FLAGS) -D_FILE_OFFSET_BITS=64 -DPTLF_NO_ZSTD -static -o $$@ $$(filter-out %.h,$$^)
endef
$(foreach t,ppc arm32 aarch64,$(eval $(call cross_prog,$(t))))

# Host references, without zstd like the cross builds: the conformance
# runner, and the runtime checks whose output the targets must reproduce.
$(CROSS_B)/host/conformance_runner_nozstd: tests/conformance_runner.c tests/memory_source.h $(RT_SRC) $(RT_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(CROSS_HOST_FLAGS) -DPTLF_NO_ZSTD -o $@ tests/conformance_runner.c $(RT_SRC)
$(CROSS_B)/host/runtime_check: cross/runtime_check.c tests/memory_source.h $(RT_SRC) $(RT_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(CROSS_HOST_FLAGS) -O2 -DPTLF_NO_ZSTD -o $@ cross/runtime_check.c $(RT_SRC)

# A small light field without zstd for the runtime checks and the example
# (made at build time, never committed). The paper's model: the example is
# the paper-only device viewer of the README's budgets (its limits, RAM and
# link); the targets run profile 3 through the conformance vectors.
$(CROSS_B)/lf12x32.ptlf: $(B)/ptlf
	@mkdir -p $(dir $@)
	$(B)/ptlf synth --model paper --cameras 12 --lights 12 --size 32 --zstd 0 -q -o $@

# Runtime checks: every output of the runtime (records, planes through
# both open paths, relight in both formats and all modes, novel views) as
# checksums, printed by the host and by each emulated target; they must
# be the same bytes. Then the conformance suite on each target.
CROSS_CHECK_FILES = $(CROSS_B)/lf12x32.ptlf $(sort $(wildcard tests/conformance/valid/*.ptlf))

$(CROSS_B)/host/runtime_check.out: $(CROSS_B)/host/runtime_check $(CROSS_B)/lf12x32.ptlf $(CROSS_CHECK_FILES)
	$(CROSS_B)/host/runtime_check $(CROSS_CHECK_FILES) > $@.tmp
	mv $@.tmp $@

define cross_qemu_test
test-qemu-$(1): $(CROSS_B)/$(1)/conformance_runner $(CROSS_B)/$(1)/runtime_check $(CROSS_B)/host/runtime_check.out
	$(QEMU_$(1)) $(CROSS_B)/$(1)/runtime_check $(CROSS_CHECK_FILES) > $(CROSS_B)/$(1)/runtime_check.out
	@if cmp -s $(CROSS_B)/host/runtime_check.out $(CROSS_B)/$(1)/runtime_check.out; then \
	  echo "runtime checks on $(1): $$$$(grep -c . $(CROSS_B)/$(1)/runtime_check.out) lines bit-identical to the host"; \
	else \
	  diff $(CROSS_B)/host/runtime_check.out $(CROSS_B)/$(1)/runtime_check.out | head -20; \
	  echo "FAIL: runtime checks on $(1) differ from the host"; exit 1; fi
	$(QEMU_$(1)) $(CROSS_B)/$(1)/conformance_runner tests/conformance
.PHONY: test-qemu-$(1)
endef
$(foreach t,ppc arm32,$(eval $(call cross_qemu_test,$(t))))

test-bigendian: test-qemu-ppc

test-conformance-nozstd: $(CROSS_B)/host/conformance_runner_nozstd
	$(CROSS_B)/host/conformance_runner_nozstd tests/conformance
.PHONY: test-conformance-nozstd

# The runtime built without profile 3 (-DPTLF_MODEL=0) and the runner
# with it: every profile 3 vector must give its status_without_profile3
# (R10a), every other vector its usual result.
$(CROSS_B)/host/conformance_runner_nomodel: tests/conformance_runner.c tests/memory_source.h $(RT_SRC) $(RT_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(CROSS_HOST_FLAGS) -DPTLF_MODEL=0 -o $@ tests/conformance_runner.c $(RT_SRC) -lzstd
test-conformance-nomodel: $(CROSS_B)/host/conformance_runner_nomodel
	$(CROSS_B)/host/conformance_runner_nomodel tests/conformance
.PHONY: test-conformance-nomodel

# ---- RAM report: the same program on the host and as Cortex-M4 code ----

M4_RUN_FLAGS := $(XFL_cortex-m4) -std=c99 -Wall -Wextra -Werror -ffunction-sections -fdata-sections \
    -DBOARD_QEMU_USER -Iruntime -Iexamples -nostartfiles --specs=nano.specs -Wl,--gc-sections

$(CROSS_B)/host/ram_report: tools/ram_report.c examples/board.h examples/board_host.c $(B)/libptlf.a
	@mkdir -p $(dir $@)
	$(CC) $(CROSS_HOST_FLAGS) -Iexamples -o $@ tools/ram_report.c examples/board_host.c $(B)/libptlf.a -lzstd
$(CROSS_B)/cortex-m4/ram_report.elf: tools/ram_report.c examples/board.h examples/board_cortex_m.c $(CROSS_RT_cortex-m4)
	$(XCC_cortex-m4) $(M4_RUN_FLAGS) -o $@ tools/ram_report.c examples/board_cortex_m.c $(CROSS_RT_cortex-m4) -lc -lgcc

ram-report: $(CROSS_B)/host/ram_report $(CROSS_B)/cortex-m4/ram_report.elf $(CROSS_RT_cortex-m4)
	@stack=$$(sh tools/stack_report.sh --viewer $(CROSS_B)/cortex-m4); \
	echo "== host (x86-64: 64-bit pointers, zstd built in; stack column: the Cortex-M4 figure)"; \
	$(CROSS_B)/host/ram_report $$stack; \
	echo "== Cortex-M4 (run under qemu-arm; stack: static worst case of the viewer path)"; \
	$(QEMU_M4) $(CROSS_B)/cortex-m4/ram_report.elf $$stack

# ---- examples/embedded_view ----

EX_SRC := examples/embedded_view.c
EX_HDR := examples/board.h $(CROSS_B)/gen/lightfield.h

# One rule makes both files (written .c last): the header follows the .c.
$(CROSS_B)/gen/lightfield.c: $(CROSS_B)/lf12x32.ptlf examples/gen_lightfield.sh
	@mkdir -p $(CROSS_B)/gen
	sh examples/gen_lightfield.sh $(CROSS_B)/lf12x32.ptlf $(CROSS_B)/gen/lightfield
$(CROSS_B)/gen/lightfield.h: $(CROSS_B)/gen/lightfield.c ;

$(CROSS_B)/examples/embedded_view_host: $(EX_SRC) examples/board_host.c $(CROSS_B)/gen/lightfield.c $(EX_HDR) $(B)/libptlf.a
	@mkdir -p $(dir $@)
	$(CC) $(CROSS_HOST_FLAGS) -I$(CROSS_B)/gen -Iexamples -o $@ $(EX_SRC) examples/board_host.c $(CROSS_B)/gen/lightfield.c $(B)/libptlf.a -lzstd

# The device link: newlib nano with the nosys stubs, as a board package
# would link it (its startup and linker script would replace crt0's).
$(CROSS_B)/examples/embedded_view_m4.elf: $(EX_SRC) examples/board_cortex_m.c $(CROSS_B)/gen/lightfield.c $(EX_HDR) $(CROSS_RT_cortex-m4)
	@mkdir -p $(dir $@)
	$(XCC_cortex-m4) $(XFL_cortex-m4) -std=c99 -Wall -Wextra -Werror -ffunction-sections -fdata-sections \
	    -I$(CROSS_B)/gen -Iruntime -Iexamples --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections \
	    -Wl,-Map=$(@:.elf=.map) -o $@ $(EX_SRC) examples/board_cortex_m.c $(CROSS_B)/gen/lightfield.c $(CROSS_RT_cortex-m4)

# The same Cortex-M4 code with a start-up for qemu-arm user mode.
$(CROSS_B)/examples/embedded_view_m4_qemu.elf: $(EX_SRC) examples/board_cortex_m.c $(CROSS_B)/gen/lightfield.c $(EX_HDR) $(CROSS_RT_cortex-m4)
	@mkdir -p $(dir $@)
	$(XCC_cortex-m4) $(M4_RUN_FLAGS) -I$(CROSS_B)/gen -o $@ $(EX_SRC) examples/board_cortex_m.c $(CROSS_B)/gen/lightfield.c $(CROSS_RT_cortex-m4) -lc -lgcc

examples-cortex-m4: $(CROSS_B)/examples/embedded_view_m4.elf $(CROSS_B)/examples/embedded_view_m4_qemu.elf
	@arm-none-eabi-size $^

examples-host: $(CROSS_B)/examples/embedded_view_host
	$(CROSS_B)/examples/embedded_view_host

# The example's frames on Cortex-M4 code must match the host's.
test-examples: $(CROSS_B)/examples/embedded_view_host $(CROSS_B)/examples/embedded_view_m4.elf $(CROSS_B)/examples/embedded_view_m4_qemu.elf
	$(CROSS_B)/examples/embedded_view_host > $(CROSS_B)/examples/host.out
	$(QEMU_M4) $(CROSS_B)/examples/embedded_view_m4_qemu.elf > $(CROSS_B)/examples/m4.out
	@cat $(CROSS_B)/examples/m4.out
	@if [ "$$(grep '^frame' $(CROSS_B)/examples/host.out)" = "$$(grep '^frame' $(CROSS_B)/examples/m4.out)" ] && \
	    grep -q '^frame' $(CROSS_B)/examples/host.out; then \
	  echo "examples: Cortex-M4 frames identical to the host's"; \
	else echo "FAIL: example frames differ between host and Cortex-M4"; exit 1; fi
.PHONY: test-examples

# The SIMD kernels of runtime/simd.h against the scalar relight where a
# target has them: NEON on aarch64 and on arm32 with -mfpu=neon, built -O2
# (the cross builds above are -Os: the scalar loop), run under qemu-user;
# the host's runs check its AVX2 kernel (where the CPU has AVX2) and, built
# -DPTLF_NO_AVX2, the SSE2 one alone (tests/unit/test_relight_simd.c does
# the first under cmocka).
SIMD_CHECK_DEPS := cross/relight_simd_check.c tests/unit/relight_simd_cases.h tests/unit/image_simd_cases.h tests/unit/simd_rows_check.h $(RT_SRC) $(RT_HDR)
SIMD_CHECK_FLAGS := -std=c11 -Wall -Wextra -Werror -O2 -static -Iruntime -Itests/unit -DPTLF_NO_ZSTD
$(CROSS_B)/simd/aarch64: $(SIMD_CHECK_DEPS)
	@mkdir -p $(dir $@)
	$(XCC_aarch64) $(SIMD_CHECK_FLAGS) -o $@ cross/relight_simd_check.c $(RT_SRC)
$(CROSS_B)/simd/arm32-neon: $(SIMD_CHECK_DEPS)
	@mkdir -p $(dir $@)
	$(XCC_arm32) $(SIMD_CHECK_FLAGS) -mfpu=neon -o $@ cross/relight_simd_check.c $(RT_SRC)
$(CROSS_B)/simd/host: $(SIMD_CHECK_DEPS)
	@mkdir -p $(dir $@)
	$(CC) $(SIMD_CHECK_FLAGS) -o $@ cross/relight_simd_check.c $(RT_SRC)
$(CROSS_B)/simd/host-sse2: $(SIMD_CHECK_DEPS)
	@mkdir -p $(dir $@)
	$(CC) $(SIMD_CHECK_FLAGS) -DPTLF_NO_AVX2 -o $@ cross/relight_simd_check.c $(RT_SRC)

test-simd-cross: $(CROSS_B)/simd/aarch64 $(CROSS_B)/simd/arm32-neon $(CROSS_B)/simd/host $(CROSS_B)/simd/host-sse2
	@set -e; $(CROSS_B)/simd/host | tee $(CROSS_B)/simd/host.out; grep -q 'kernel: SSE2' $(CROSS_B)/simd/host.out || uname -m | grep -qv x86_64
	@$(CROSS_B)/simd/host-sse2
	@set -e; qemu-arm $(CROSS_B)/simd/arm32-neon | tee $(CROSS_B)/simd/arm32.out; grep -q 'kernel: NEON' $(CROSS_B)/simd/arm32.out
	@if command -v qemu-aarch64 >/dev/null 2>&1; then \
	  qemu-aarch64 $(CROSS_B)/simd/aarch64 | tee $(CROSS_B)/simd/aarch64.out && grep -q 'kernel: NEON' $(CROSS_B)/simd/aarch64.out; \
	else echo "test-simd-cross: aarch64 SKIPPED (no qemu-aarch64)"; fi
.PHONY: test-simd-cross

# Instructions per pixel of the relight kernels on aarch64 and arm32,
# NEON and scalar, counted under qemu-user (cross/neon_count.sh; about ten
# minutes, not part of `make bench`).
.PHONY: bench-neon
bench-neon:
	@sh cross/neon_count.sh

cross-check-tools:
	@for t in $(CROSS_TOOLS); do command -v $$t >/dev/null 2>&1 || { echo "missing $$t"; exit 1; }; done

# Everything, with the targets checked; skipped (with a note) on machines
# without the cross toolchains and qemu (tools/deps.sh installs them).
test-cross:
	@if $(MAKE) --no-print-directory -s cross-check-tools >/dev/null 2>&1; then \
	  $(MAKE) --no-print-directory test-cross-run; \
	else echo "test-cross: SKIPPED ($$($(MAKE) --no-print-directory -s cross-check-tools))"; fi

test-cross-run: cross-build test-conformance-nozstd
	sh tools/cross_sizes.sh --check $(CROSS_B)
	sh tools/stack_report.sh --check $(CROSS_B)/cortex-m4
	@$(MAKE) --no-print-directory ram-report > $(CROSS_B)/ram_report.out; cat $(CROSS_B)/ram_report.out
	@grep -q '^check: RAM' $(CROSS_B)/ram_report.out && ! grep -q '^FAIL' $(CROSS_B)/ram_report.out
	@$(MAKE) --no-print-directory test-qemu-ppc test-qemu-arm32 test-examples test-simd-cross
	@echo "test-cross: passed"
.PHONY: test-cross-run
