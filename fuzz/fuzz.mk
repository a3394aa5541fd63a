# fuzz/fuzz.mk - fuzzing, included by the top Makefile.
#
#   make fuzz-replay   the harness as a plain program, built with $(CC) and
#                      with $(CLANG) under ASan+UBSan, over the seed corpus
#                      and tests/crashers/ (part of `make test`)
#   make fuzz          libFuzzer campaign: FUZZ_SECONDS (600), FUZZ_JOBS (1)
#   make fuzz-smoke    the same for 60 s (CI)
#   make fuzz-merge    shrink fuzz/corpus-work to the inputs that add coverage
#   make fuzz-afl      AFL++ build, when afl-clang-fast exists
#
# The runtime is compiled from its sources ($(RT_SRC)) for every variant,
# with its own warning flags ($(RT_WARN)), never from the regular objects.

FUZZ_SECONDS ?= 600
FUZZ_JOBS    ?= 1
FUZZ_MAX_LEN ?= 65536
FUZZ_FLAGS   ?=

FUZZ_DIR     := $(B)/fuzz
FUZZ_RT_HDR  := $(wildcard runtime/*.h)
FUZZ_HSRC    := $(sort $(wildcard fuzz/fuzz_container*.c)) fuzz/fuzz_common.c
FUZZ_HDR     := fuzz/fuzz_common.h fuzz/fuzz_container.h
FUZZ_SAN     := -fsanitize=address,undefined -fno-sanitize-recover=all -g -O1
FUZZ_HWARN   := -std=c11 -Wall -Wextra -Wpedantic -Werror
FUZZ_INC     := -Iruntime -Ifuzz
FUZZ_LIBS    := -lzstd
FUZZ_ENV     := ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=0 \
                UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# Seed corpus: directories that do not exist (yet) are skipped.
FUZZ_SEED_DIRS = $(wildcard tests/conformance/valid tests/conformance/invalid \
                            fuzz/corpus tests/crashers)

FUZZ_REPLAY_GCC   := $(FUZZ_DIR)/gcc/replay
FUZZ_REPLAY_CLANG := $(FUZZ_DIR)/clang/replay
FUZZ_LIBFUZZER    := $(FUZZ_DIR)/libfuzzer/fuzz_container
FUZZ_DEPS := $(RT_SRC) $(FUZZ_RT_HDR) $(FUZZ_HSRC) $(FUZZ_HDR) fuzz/fuzz.mk

# $(call fuzz_build,compiler,out,extra flags,extra sources)
# Runtime objects with the runtime's flags, harness with the harness's.
define fuzz_build
	@mkdir -p $(dir $(2))obj
	@set -e; for f in $(RT_SRC); do \
	    o=$(dir $(2))obj/rt_$$(basename $$f .c).o; \
	    echo "  $(1) $$f"; \
	    $(1) $(RT_WARN) $(3) -Iruntime -c $$f -o $$o; \
	done
	@set -e; for f in $(FUZZ_HSRC) $(4); do \
	    o=$(dir $(2))obj/h_$$(basename $$f .c).o; \
	    echo "  $(1) $$f"; \
	    $(1) $(FUZZ_HWARN) $(3) $(FUZZ_INC) -c $$f -o $$o; \
	done
	$(1) $(3) -o $(2) $(dir $(2))obj/*.o $(FUZZ_LIBS)
endef

$(FUZZ_REPLAY_GCC): $(FUZZ_DEPS) fuzz/replay_main.c
	@rm -rf $(dir $@)obj
	$(call fuzz_build,$(CC),$@,$(FUZZ_SAN),fuzz/replay_main.c)

$(FUZZ_REPLAY_CLANG): $(FUZZ_DEPS) fuzz/replay_main.c
	@rm -rf $(dir $@)obj
	$(call fuzz_build,$(CLANG),$@,$(FUZZ_SAN),fuzz/replay_main.c)

$(FUZZ_LIBFUZZER): $(FUZZ_DEPS)
	@rm -rf $(dir $@)obj
	$(call fuzz_build,$(CLANG),$@,-fsanitize=fuzzer$(comma)address$(comma)undefined -fno-sanitize-recover=all -g -O1,)

comma := ,

.PHONY: fuzz fuzz-replay fuzz-smoke fuzz-build fuzz-afl fuzz-seed fuzz-merge
fuzz-build: $(FUZZ_REPLAY_GCC) $(FUZZ_REPLAY_CLANG) $(FUZZ_LIBFUZZER)

fuzz-replay: $(FUZZ_REPLAY_GCC) $(FUZZ_REPLAY_CLANG)
	@echo "== fuzz-replay ($(CC)) over: $(or $(FUZZ_SEED_DIRS),nothing)"
	@$(FUZZ_ENV) $(FUZZ_REPLAY_GCC) $(FUZZ_SEED_DIRS)
	@echo "== fuzz-replay ($(CLANG)) over: $(or $(FUZZ_SEED_DIRS),nothing)"
	@$(FUZZ_ENV) $(FUZZ_REPLAY_CLANG) $(FUZZ_SEED_DIRS)

# Working corpus: gitignored, kept between campaigns, topped up with the
# seeds. libFuzzer writes new inputs there, crashes to $(B)/fuzz-artifacts/.
fuzz-seed:
	@mkdir -p fuzz/corpus-work $(B)/fuzz-artifacts
	@set -e; for d in $(FUZZ_SEED_DIRS); do \
	    find $$d -type f ! -name '*.md' ! -name '*.expect' ! -name '*.py' \
	        ! -name '.*' -exec cp -n {} fuzz/corpus-work/ \; ; \
	done
	@echo "fuzz: corpus-work holds $$(ls fuzz/corpus-work | wc -l) inputs"

fuzz: $(FUZZ_LIBFUZZER) fuzz-seed
	@mkdir -p $(FUZZ_DIR)/run
	@echo "fuzz: $(FUZZ_SECONDS) s, $(FUZZ_JOBS) job(s), log in $(B)/fuzz.log"
	@set -e; top=$$(pwd); \
	if [ "$(FUZZ_JOBS)" -le 1 ]; then \
	    $(FUZZ_ENV) $(FUZZ_LIBFUZZER) -max_len=$(FUZZ_MAX_LEN) \
	        -max_total_time=$(FUZZ_SECONDS) -print_final_stats=1 \
	        -dict=fuzz/ptlf.dict -timeout=10 -rss_limit_mb=2048 \
	        -artifact_prefix=$(B)/fuzz-artifacts/ $(FUZZ_FLAGS) \
	        fuzz/corpus-work 2>&1 | tee $(B)/fuzz.log; \
	else \
	    rm -f $(FUZZ_DIR)/run/fuzz-*.log; \
	    ( cd $(FUZZ_DIR)/run && $(FUZZ_ENV) $$top/$(FUZZ_LIBFUZZER) \
	        -max_len=$(FUZZ_MAX_LEN) -max_total_time=$(FUZZ_SECONDS) \
	        -print_final_stats=1 -dict=$$top/fuzz/ptlf.dict -timeout=10 \
	        -rss_limit_mb=2048 -artifact_prefix=$$top/$(B)/fuzz-artifacts/ \
	        -jobs=$(FUZZ_JOBS) -workers=$(FUZZ_JOBS) $(FUZZ_FLAGS) \
	        $$top/fuzz/corpus-work ) > $(B)/fuzz.log 2>&1 || true; \
	    cat $(FUZZ_DIR)/run/fuzz-*.log >> $(B)/fuzz.log; \
	fi; \
	echo "== fuzz summary ($(B)/fuzz.log)"; \
	grep -E '^#[0-9]+.*(DONE|cov:)' $(B)/fuzz.log | tail -n 1 || true; \
	grep -E 'stat::(number_of_executed_units|average_exec_per_sec|new_units_added|peak_rss_mb)' $(B)/fuzz.log || true; \
	echo "corpus-work: $$(ls fuzz/corpus-work | wc -l) inputs, $$(du -sk fuzz/corpus-work | cut -f1) KiB"; \
	if ls $(B)/fuzz-artifacts/* >/dev/null 2>&1; then \
	    echo "fuzz: FINDINGS in $(B)/fuzz-artifacts/:"; ls -l $(B)/fuzz-artifacts/; exit 1; \
	fi; \
	if grep -qE '^==[0-9]+==ERROR|runtime error:|==ptlf-fuzz== FAILURE|deadly signal' $(B)/fuzz.log; then \
	    echo "fuzz: a failure is in the log"; exit 1; \
	fi

fuzz-merge: $(FUZZ_LIBFUZZER)
	@rm -rf $(FUZZ_DIR)/corpus-merge && mkdir -p $(FUZZ_DIR)/corpus-merge
	@$(FUZZ_ENV) $(FUZZ_LIBFUZZER) -merge=1 -max_len=$(FUZZ_MAX_LEN) \
	    $(FUZZ_DIR)/corpus-merge fuzz/corpus-work 2>&1 | grep -E 'MERGE-OUTER: [0-9]+ new files' || true
	@rm -rf fuzz/corpus-work && mv $(FUZZ_DIR)/corpus-merge fuzz/corpus-work
	@echo "fuzz-merge: corpus-work holds $$(ls fuzz/corpus-work | wc -l) inputs"

# the container harness beside the other targets' campaigns (targets.mk):
# with -j2 two at a time
.PHONY: fuzz-smoke-container
fuzz-smoke: fuzz-smoke-container
fuzz-smoke-container:
	@$(MAKE) --no-print-directory fuzz FUZZ_SECONDS=60

# AFL++ (optional): afl-clang-fast with ASan/UBSan, libFuzzer-style driver.
FUZZ_AFL_CC := $(shell command -v afl-clang-fast 2>/dev/null)
fuzz-afl:
ifeq ($(FUZZ_AFL_CC),)
	@echo "fuzz-afl: afl-clang-fast not installed; skipped"
else
	@rm -rf $(FUZZ_DIR)/afl/obj
	$(call fuzz_build,$(FUZZ_AFL_CC),$(FUZZ_DIR)/afl/fuzz_container,-fsanitize=fuzzer$(comma)address$(comma)undefined -g -O1,)
	@echo "run: afl-fuzz -i fuzz/corpus-work -o $(B)/afl-out -- $(FUZZ_DIR)/afl/fuzz_container"
endif
