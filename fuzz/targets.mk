# fuzz/targets.mk - the fuzz targets beyond the container harness
# (fuzz/fuzz.mk): the novel-view renderer, HP .ptm import, .lp files,
# CHI .rti files and relight info.json (seeds made at build time by
# fuzz/make_rti_seeds.py into $(FUZZ_DIR)/seeds-*).
# Each builds as a replay program under ASan+UBSan with gcc and clang (run
# by `make test` through fuzz-replay) and as a libFuzzer binary (run by
# fuzz-smoke for FUZZ_TARGET_SECONDS each, and by `make fuzz-targets`).

FUZZ_TARGET_SECONDS ?= 60
FUZZ_XSAN := -fsanitize=address,undefined -fno-sanitize-recover=all -g -O1
FUZZ_XFLAGS := -std=c11 -D_DEFAULT_SOURCE -Wall -Wextra -Werror $(ENC_INC) -Ifuzz
FUZZ_PARSER_SRC := encoder/ptm/hp_ptm.c encoder/ptm/ptm_convert.c encoder/container/quantize.c \
                   encoder/common/diag.c encoder/container/atomic_file.c encoder/container/writer.c \
                   encoder/container/writer_check.c
FUZZ_RTI_SRC := encoder/rti/rti_image.c encoder/rti/rti_file.c encoder/common/diag.c \
                encoder/container/atomic_file.c
FUZZ_RELIGHT_SRC := encoder/rti/rti_image.c encoder/rti/relight_dir.c encoder/rti/relight_jpeg.c \
                    encoder/common/diag.c
FUZZ_XDEPS := $(RT_SRC) $(wildcard runtime/*.h) fuzz/fuzz_common.c fuzz/fuzz_common.h \
              fuzz/targets.mk $(FUZZ_PARSER_SRC) $(FUZZ_RTI_SRC) $(FUZZ_RELIGHT_SRC) \
              $(wildcard encoder/rti/*.h)

# $(1) compiler, $(2) output, $(3) sanitizer/fuzzer flags, $(4) harness
# source, $(5) defines, $(6) extra sources
define fuzz_xbuild
	@mkdir -p $(dir $(2))
	$(1) $(FUZZ_XFLAGS) $(3) $(5) -o $(2) $(4) fuzz/fuzz_common.c $(6) $(RT_SRC) \
	    -lzstd -ljpeg -lm
endef

FUZZ_X := render ptm lp mesh rti relight
fuzz_x_src_render := fuzz/fuzz_render.c
fuzz_x_src_ptm := fuzz/fuzz_parsers.c
fuzz_x_src_lp := fuzz/fuzz_parsers.c
fuzz_x_def_ptm := -DFUZZ_PARSER_PTM
fuzz_x_def_lp := -DFUZZ_PARSER_LP
fuzz_x_extra_ptm := $(FUZZ_PARSER_SRC)
fuzz_x_extra_lp := encoder/ptm/lp_file.c
fuzz_x_seeds_render := $(wildcard tests/conformance/valid tests/crashers/render)
fuzz_x_seeds_ptm := $(wildcard fuzz/corpus-ptm tests/crashers/ptm)
fuzz_x_seeds_lp := $(wildcard fuzz/corpus-lp tests/crashers/lp)
fuzz_x_src_rti := fuzz/fuzz_parsers.c
fuzz_x_src_relight := fuzz/fuzz_parsers.c
fuzz_x_def_rti := -DFUZZ_PARSER_RTI
fuzz_x_def_relight := -DFUZZ_PARSER_RELIGHT
fuzz_x_extra_rti := $(FUZZ_RTI_SRC)
fuzz_x_extra_relight := $(FUZZ_RELIGHT_SRC)
fuzz_x_seeds_rti := $(FUZZ_DIR)/seeds-rti $(wildcard tests/crashers/rti)
fuzz_x_seeds_relight := $(FUZZ_DIR)/seeds-relight $(wildcard tests/crashers/relight)

# Seeds for rti and relight, made from a script rather than kept as files.
FUZZ_RTI_SEEDS := $(FUZZ_DIR)/seeds-rti/.made
$(FUZZ_RTI_SEEDS): fuzz/make_rti_seeds.py
	@mkdir -p $(dir $@)
	$(PYTHON) fuzz/make_rti_seeds.py $(FUZZ_DIR)/seeds-rti $(FUZZ_DIR)/seeds-relight
	@touch $@
fuzz_x_src_mesh := fuzz/fuzz_mesh.c
fuzz_x_extra_mesh = encoder/mesh/acquire_mesh.c encoder/mesh/mesh_uv.c encoder/common/diag.c encoder/mesh/mesh_obj_check.c encoder/mesh/mesh_isolated.c \
    encoder/mesh/material_convert.c encoder/mesh/material_mtl.c encoder/mesh/gltf_check.c encoder/image/image_io.c encoder/ptm/ptm_fit.c \
    $(FUZZ_DIR)/$(1)/mesh_draco.o
fuzz_x_seeds_mesh := $(wildcard fuzz/corpus-mesh tests/crashers/mesh)

# The draco shim is C++: compiled with the matching C++ compiler and the
# same sanitizers, linked with draco and the C++ runtime.
$(FUZZ_DIR)/gcc/mesh_draco.o: encoder/mesh/mesh_draco.cc encoder/mesh/mesh.h encoder/mesh/material_src.h
	@mkdir -p $(dir $@)
	g++ -std=c++17 $(FUZZ_XSAN) -fno-sanitize=vptr -I/usr/include/eigen3 $(ENC_INC) -c $< -o $@
$(FUZZ_DIR)/clang/mesh_draco.o $(FUZZ_DIR)/libfuzzer/mesh_draco.o: encoder/mesh/mesh_draco.cc encoder/mesh/mesh.h encoder/mesh/material_src.h
	@mkdir -p $(dir $@)
	clang++ -std=c++17 $(FUZZ_XSAN) -fno-sanitize=vptr -I/usr/include/eigen3 $(ENC_INC) -c $< -o $@

FUZZ_XSRCS := fuzz/fuzz_render.c fuzz/fuzz_parsers.c fuzz/fuzz_mesh.c encoder/ptm/lp_file.c encoder/mesh/acquire_mesh.c encoder/mesh/mesh_uv.c encoder/mesh/mesh_obj_check.c encoder/mesh/mesh_isolated.c \
              encoder/mesh/material_convert.c encoder/mesh/material_mtl.c encoder/mesh/gltf_check.c
FUZZ_MESH_LIBS = $(if $(filter mesh,$*),-ldraco -lcjson -lpng -llapacke -llapack -lpthread -lstdc++) \
                 $(if $(filter relight,$*),-lcjson)

$(FUZZ_DIR)/gcc/replay-%: $(FUZZ_XDEPS) $(FUZZ_XSRCS) fuzz/replay_main.c $(FUZZ_DIR)/gcc/mesh_draco.o
	$(call fuzz_xbuild,$(CC),$@,$(FUZZ_XSAN),$(fuzz_x_src_$*) fuzz/replay_main.c,$(fuzz_x_def_$*),$(call fuzz_x_extra_$*,gcc) $(FUZZ_MESH_LIBS))

$(FUZZ_DIR)/clang/replay-%: $(FUZZ_XDEPS) $(FUZZ_XSRCS) fuzz/replay_main.c $(FUZZ_DIR)/clang/mesh_draco.o
	$(call fuzz_xbuild,$(CLANG),$@,$(FUZZ_XSAN),$(fuzz_x_src_$*) fuzz/replay_main.c,$(fuzz_x_def_$*),$(call fuzz_x_extra_$*,clang) $(FUZZ_MESH_LIBS))

$(FUZZ_DIR)/libfuzzer/fuzz_%: $(FUZZ_XDEPS) $(FUZZ_XSRCS) $(FUZZ_DIR)/libfuzzer/mesh_draco.o
	$(call fuzz_xbuild,$(CLANG),$@,-fsanitize=fuzzer$(comma)address$(comma)undefined -fno-sanitize-recover=all -g -O1,$(fuzz_x_src_$*),$(fuzz_x_def_$*),$(call fuzz_x_extra_$*,libfuzzer) $(FUZZ_MESH_LIBS))

.PHONY: fuzz-replay-targets fuzz-targets
fuzz-replay: fuzz-replay-targets
fuzz-replay-targets: $(foreach t,$(FUZZ_X),$(FUZZ_DIR)/gcc/replay-$(t) $(FUZZ_DIR)/clang/replay-$(t)) $(FUZZ_RTI_SEEDS)
	@set -e; for t in $(FUZZ_X); do for c in gcc clang; do \
	    case $$t in render) s="$(fuzz_x_seeds_render)";; ptm) s="$(fuzz_x_seeds_ptm)";; lp) s="$(fuzz_x_seeds_lp)";; mesh) s="$(fuzz_x_seeds_mesh)";; \
	        rti) s="$(fuzz_x_seeds_rti)";; relight) s="$(fuzz_x_seeds_relight)";; esac; \
	    echo "== fuzz-replay $$t ($$c) over: $$s"; \
	    $(FUZZ_ENV) $(FUZZ_DIR)/$$c/replay-$$t $$s; \
	done; done

# A campaign per target; findings go to $(B)/fuzz-artifacts-<target>/.
# One rule per target, so that `make -j2 fuzz-smoke` runs two campaigns at
# a time (each campaign is one process on one core).
FUZZ_SMOKE_X := $(FUZZ_X:%=fuzz-smoke-%)
.PHONY: $(FUZZ_SMOKE_X)
fuzz-targets: $(FUZZ_SMOKE_X)
$(FUZZ_SMOKE_X): fuzz-smoke-%: $(FUZZ_DIR)/libfuzzer/fuzz_% $(FUZZ_RTI_SEEDS)
	@set -e; t=$*; \
	    case $$t in render) s="$(fuzz_x_seeds_render)";; ptm) s="$(fuzz_x_seeds_ptm)";; lp) s="$(fuzz_x_seeds_lp)";; mesh) s="$(fuzz_x_seeds_mesh)";; \
	        rti) s="$(fuzz_x_seeds_rti)";; relight) s="$(fuzz_x_seeds_relight)";; esac; \
	    mkdir -p fuzz/corpus-work-$$t $(B)/fuzz-artifacts-$$t; \
	    for d in $$s; do cp -n $$d/* fuzz/corpus-work-$$t/ 2>/dev/null || true; done; \
	    $(FUZZ_ENV) $(FUZZ_DIR)/libfuzzer/fuzz_$$t -max_len=65536 \
	        -max_total_time=$(FUZZ_TARGET_SECONDS) -print_final_stats=1 -timeout=10 \
	        -rss_limit_mb=2048 -artifact_prefix=$(B)/fuzz-artifacts-$$t/ \
	        fuzz/corpus-work-$$t > $(B)/fuzz-$$t.log 2>&1 || true; \
	    echo "== fuzz $$t: $(FUZZ_TARGET_SECONDS) s"; \
	    grep -E '^#[0-9]+.*(DONE|cov:)' $(B)/fuzz-$$t.log | tail -n 1 || true; \
	    grep -E 'stat::(number_of_executed_units|average_exec_per_sec)' $(B)/fuzz-$$t.log || true; \
	    if ls $(B)/fuzz-artifacts-$$t/* >/dev/null 2>&1 || \
	       grep -qE '^==[0-9]+==ERROR|runtime error:|==ptlf-fuzz== FAILURE|deadly signal' $(B)/fuzz-$$t.log; then \
	        echo "fuzz $$t: FINDINGS (see $(B)/fuzz-$$t.log, $(B)/fuzz-artifacts-$$t/)"; exit 1; \
	    fi

fuzz-smoke: fuzz-targets
