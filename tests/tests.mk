# tests/tests.mk - included by the top Makefile.
#
# Every tests/unit/test_*.c is a cmocka program linked with the encoder and
# runtime libraries; `make test` builds and runs them all, then the
# conformance suite, the round trip, the runtime's promises (symbols,
# compilers, freestanding) and the fuzz corpus replay under sanitizers.

UNIT_SRC := $(sort $(wildcard tests/unit/test_*.c))
UNIT_BIN := $(UNIT_SRC:tests/unit/%.c=$(B)/tests/%)
TEST_CFLAGS := -std=c11 -D_DEFAULT_SOURCE -Wall -Wextra -Werror -O1 -g $(ENC_INC) -Iencoder/cli -Itests/unit
TEST_LIBS := $(B)/libptlf_encoder.a $(B)/libptlf.a -lcmocka $(ENC_LIBS)

$(B)/tests/test_%: tests/unit/test_%.c $(wildcard tests/unit/*.h) $(B)/libptlf_encoder.a $(B)/libptlf.a
	@mkdir -p $(dir $@)
	$(CC) $(TEST_CFLAGS) -o $@ $< $(TEST_LIBS)

$(B)/tests/conformance_runner: tests/conformance_runner.c tests/memory_source.h $(B)/libptlf.a
	@mkdir -p $(dir $@)
	$(CC) $(TEST_CFLAGS) -o $@ $< $(B)/libptlf.a -lzstd

.PHONY: test test-build test-unit test-conformance test-vectors test-cli test-runtime-promises
test: deps
	@$(MAKE) --no-print-directory test-build
	@$(MAKE) --no-print-directory test-vectors test-unit test-conformance test-cli test-runtime-promises test-rti-ref
	@$(MAKE) --no-print-directory test-corruption test-msan test-crash-safety test-install
	@$(MAKE) --no-print-directory fuzz-replay
	@$(MAKE) --no-print-directory test-cross
	@$(MAKE) --no-print-directory test-web
	@echo "make test: all test groups passed"

test-build: all $(UNIT_BIN) $(B)/tests/conformance_runner $(B)/tests/p4_sample $(B)/tests/p4_normals

# A random profile 4 file by the encoder's ptlf_image_write (test-cli,
# fuzz seeds, bench).
$(B)/tests/p4_sample: tests/cli/p4_sample.c tests/unit/p4_file.h tests/unit/p4_image_src.h tests/unit/p3_file.h $(B)/libptlf_encoder.a $(B)/libptlf.a
	@mkdir -p $(dir $@)
	$(CC) $(TEST_CFLAGS) -o $@ $< $(TEST_LIBS)

# A profile 4 file of known normals (test_image_modes.sh, issue 16).
$(B)/tests/p4_normals: tests/cli/p4_normals.c $(B)/libptlf_encoder.a $(B)/libptlf.a
	@mkdir -p $(dir $@)
	$(CC) $(TEST_CFLAGS) -o $@ $< $(TEST_LIBS)

# The independent float64 reference relight of the classic RTI formats
# (tests/reference/rti_ref.py, issue 16) checks itself: its bases against
# hand values and quadrature, synthetic .rti/relight models, and the shared
# vase.rti and relight sets (skipped when ../shared/data is absent).
.PHONY: test-rti-ref
test-rti-ref:
	/usr/bin/python3 tests/reference/test_rti_ref.py

# The checked-in vectors are exactly what the spec-only generator makes.
test-vectors:
	$(PYTHON) tests/conformance/gen_vectors.py --check

test-unit: $(UNIT_BIN)
	@set -e; for t in $(UNIT_BIN); do echo "== $$t"; PTLF_SHARED=../shared $$t; done

# With profile 3 (the default build: real statuses and relights of the
# profile 3 vectors) and without it (-DPTLF_MODEL=0: their
# status_without_profile3, R10a; cross/cross.mk).
test-conformance: $(B)/tests/conformance_runner $(B)/tests/image_r10a $(B)/tests/image_r10a_nomodel
	$(B)/tests/conformance_runner tests/conformance
	@$(MAKE) --no-print-directory test-conformance-nomodel
	$(B)/tests/image_r10a
	$(B)/tests/image_r10a_nomodel

# R10a for profile 4: the runtime built without it (with profile 3, and
# the paper-only build) refuses it after phase A.
$(B)/tests/image_r10a: tests/image_r10a.c tests/unit/p4_file.h tests/unit/p3_file.h $(RT_SRC) $(RT_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(TEST_CFLAGS) -DPTLF_IMAGE_MODEL=0 -o $@ tests/image_r10a.c $(RT_SRC) -lzstd -lm
$(B)/tests/image_r10a_nomodel: tests/image_r10a.c tests/unit/p4_file.h tests/unit/p3_file.h $(RT_SRC) $(RT_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(TEST_CFLAGS) -DPTLF_MODEL=0 -o $@ tests/image_r10a.c $(RT_SRC) -lzstd -lm

test-cli: $(B)/ptlf $(B)/tests/p4_sample $(B)/tests/p4_normals
	sh tests/cli/test_cli.sh $(B)/ptlf
	sh tests/cli/test_parts.sh $(B)/ptlf
	sh tests/cli/test_model.sh $(B)/ptlf
	PTLF_SHARED=../shared sh tests/cli/test_rti.sh $(B)/ptlf
	PTLF_SHARED=../shared sh tests/cli/test_rti_import.sh $(B)/ptlf
	sh tests/cli/test_image.sh $(B)/ptlf $(B)/tests/p4_sample
	PTLF_SHARED=../shared sh tests/cli/test_image_modes.sh $(B)/ptlf $(B)/tests/p4_normals

# A real one-node Slurm cluster on localhost runs the array job script
# (tools/cluster/encode_slurm.sh) as a 4-part encode; the merged file must
# equal the one-run encode. About 40-100 s, most of it Slurm's start-up and
# polling: .ci/run calls it after `make test`. Needs root.
.PHONY: test-slurm
test-slurm: $(B)/ptlf
	@sh tools/deps.sh slurm
	sh tests/slurm_test.sh $(B)/ptlf

test-runtime-promises:
	sh tests/runtime_promises.sh
	@$(MAKE) --no-print-directory stack-report-host

# Every truncation and every bit flip of every valid vector, under
# ASan+UBSan; the conformance runner and the same sweep under MSan (clang;
# zstd compiled out, since libzstd is not instrumented).
SAN_FLAGS := -std=c11 -D_DEFAULT_SOURCE -O1 -g -Iruntime
$(B)/san/corruption_test: tests/corruption_test.c $(RT_SRC) $(RT_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(SAN_FLAGS) -fsanitize=address,undefined -fno-sanitize-recover=all -o $@ tests/corruption_test.c $(RT_SRC) -lzstd
$(B)/msan/conformance_runner: tests/conformance_runner.c tests/memory_source.h $(RT_SRC) $(RT_HDR)
	@mkdir -p $(dir $@)
	$(CLANG) $(SAN_FLAGS) -fsanitize=memory -fno-omit-frame-pointer -DPTLF_NO_ZSTD -o $@ tests/conformance_runner.c $(RT_SRC)
$(B)/msan/corruption_test: tests/corruption_test.c $(RT_SRC) $(RT_HDR)
	@mkdir -p $(dir $@)
	$(CLANG) $(SAN_FLAGS) -fsanitize=memory -fno-omit-frame-pointer -DPTLF_NO_ZSTD -o $@ tests/corruption_test.c $(RT_SRC)

.PHONY: test-corruption test-msan test-crash-safety test-valgrind
test-corruption: $(B)/san/corruption_test
	$(B)/san/corruption_test tests/conformance/valid

test-msan: $(B)/msan/conformance_runner $(B)/msan/corruption_test
	$(B)/msan/conformance_runner tests/conformance
	$(B)/msan/corruption_test tests/conformance/valid

test-crash-safety: $(B)/ptlf
	PTLF_SHARED=../shared sh tests/crash_safety.sh $(B)/ptlf

# valgrind memcheck of the tool's paths (about a minute; CI runs it).
test-valgrind: $(B)/ptlf
	sh tests/valgrind_cli.sh $(B)/ptlf

test-install: all
	sh tests/install_test.sh
