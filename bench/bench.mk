# bench/bench.mk - `make bench`: speed and memory targets, measured side
# by side in one run (the machines are shared and noisy), plus callgrind
# instruction counts where a stable number is needed.
#
# The runtime is built twice: -O3 -march=native (what a deployment on this
# machine would use) and -O3 for generic x86-64 (SSE2; also what valgrind
# can run: it has no AVX-512).
BENCH_CFLAGS := -std=c11 -O2 -Iruntime -Itests/unit
RT_BENCH_NATIVE := $(RT_SRC:runtime/%.c=$(B)/bench/native/%.o)
RT_BENCH_GENERIC := $(RT_SRC:runtime/%.c=$(B)/bench/generic/%.o)

$(B)/bench/native/%.o: runtime/%.c $(RT_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(RT_WARN) -O3 -march=native -Iruntime -c $< -o $@

$(B)/bench/generic/%.o: runtime/%.c $(RT_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(RT_WARN) -O3 -Iruntime -c $< -o $@

$(B)/bench/relight_bench_native: bench/relight_bench.c tests/unit/p3_file.h $(RT_BENCH_NATIVE)
	$(CC) $(BENCH_CFLAGS) -o $@ $(filter-out %.h,$^) -lzstd

$(B)/bench/relight_bench_generic: bench/relight_bench.c tests/unit/p3_file.h $(RT_BENCH_GENERIC)
	$(CC) $(BENCH_CFLAGS) -o $@ $(filter-out %.h,$^) -lzstd

.PHONY: bench bench-relight
bench: bench-relight

bench-relight: $(B)/bench/relight_bench_native $(B)/bench/relight_bench_generic
	@echo "== relight, -O3 -march=native"
	@$(B)/bench/relight_bench_native
	@echo "== relight, -O3 generic x86-64"
	@$(B)/bench/relight_bench_generic
	@if command -v valgrind >/dev/null; then \
	  valgrind --tool=callgrind --callgrind-out-file=$(B)/bench/callgrind.relight \
	    $(B)/bench/relight_bench_generic --callgrind 4 >/dev/null 2>$(B)/bench/callgrind.log || exit 1; \
	  valgrind --tool=callgrind --callgrind-out-file=$(B)/bench/callgrind.relight0 \
	    $(B)/bench/relight_bench_generic --callgrind 0 >/dev/null 2>$(B)/bench/callgrind0.log || exit 1; \
	  t4=$$(sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' $(B)/bench/callgrind.log); \
	  t0=$$(sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' $(B)/bench/callgrind0.log); \
	  echo "callgrind (generic build): $$(( (t4 - t0) / 4 )) instructions per 512x512 frame, $$(( (t4 - t0) * 100 / (4*512*512) )) / 100 per pixel"; \
	fi

# Camera relight of a profile 1 camera (§9, front set) and of a profile 3
# camera (§15.5 with horizon and visibility) side by side: callgrind
# instructions per pixel of the generic build, 4 frames minus 0 frames.
.PHONY: bench-relight-model
bench: bench-relight-model
bench-relight-model: $(B)/bench/relight_bench_native $(B)/bench/relight_bench_generic
	@$(B)/bench/relight_bench_native --model | head -1
	@command -v valgrind >/dev/null || { echo "bench-relight-model: no valgrind"; exit 0; }; \
	for m in "" --model; do \
	  valgrind --tool=callgrind --callgrind-out-file=$(B)/bench/callgrind.rm4 \
	    $(B)/bench/relight_bench_generic $$m --callgrind 4 >/dev/null 2>$(B)/bench/callgrind.rm4.log || exit 1; \
	  valgrind --tool=callgrind --callgrind-out-file=$(B)/bench/callgrind.rm0 \
	    $(B)/bench/relight_bench_generic $$m --callgrind 0 >/dev/null 2>$(B)/bench/callgrind.rm0.log || exit 1; \
	  t4=$$(sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' $(B)/bench/callgrind.rm4.log); \
	  t0=$$(sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' $(B)/bench/callgrind.rm0.log); \
	  echo "callgrind, camera relight 512x512 RGB888 of a profile $$( [ -n "$$m" ] && echo 3 || echo 1 ) camera: $$(( (t4 - t0) * 100 / (4*512*512) )) / 100 instructions per pixel"; \
	done

# Novel views against the analytic ground truth, and their speed.
$(B)/bench/view_quality: bench/view_quality.c bench/bench_views.h bench/bench_common.h $(B)/libptlf_encoder.a $(RT_BENCH_NATIVE)
	$(CC) -std=c11 -O2 -D_GNU_SOURCE $(ENC_INC) -o $@ bench/view_quality.c \
	    $(B)/libptlf_encoder.a $(RT_BENCH_NATIVE) $(ENC_LIBS) -lpthread

.PHONY: bench-view
bench: bench-view
bench-view: $(B)/bench/view_quality
	@echo "== novel views (runtime -O3 -march=native)"
	@$(B)/bench/view_quality --views 20 --size 128 --out 256 --model quad9
	@$(B)/bench/view_quality --views 20 --size 128 --out 256 --model paper

$(B)/bench/view_speed: bench/view_speed.c bench/bench_views.h bench/bench_common.h $(B)/libptlf_encoder.a $(RT_BENCH_NATIVE)
	$(CC) -std=c11 -O2 -D_GNU_SOURCE $(ENC_INC) -o $@ bench/view_speed.c \
	    $(B)/libptlf_encoder.a $(RT_BENCH_NATIVE) $(ENC_LIBS) -lpthread
$(B)/bench/view_speed_generic: bench/view_speed.c bench/bench_views.h bench/bench_common.h $(B)/libptlf_encoder.a $(RT_BENCH_GENERIC)
	$(CC) -std=c11 -O2 -D_GNU_SOURCE $(ENC_INC) -o $@ bench/view_speed.c \
	    $(B)/libptlf_encoder.a $(RT_BENCH_GENERIC) $(ENC_LIBS) -lpthread
# 512x512 views of 12, 42 and 162 camera light fields (128x128 cameras,
# raw planes used in place): frames per second on one and two threads,
# and callgrind instructions per pixel of the generic build.
VIEW_SPEED_CAMS ?= 12 42 162
.PHONY: bench-view-speed
bench: bench-view-speed
# (remade when the tool changes: the encoder decides what is rendered)
# the paper's model (speed-N) and --model quad9 (speed-q9-N: horizon, bits
# on 162 directions) side by side
$(B)/bench/speed-q9-%.ptlf: $(B)/ptlf
	@mkdir -p $(dir $@)
	$(B)/ptlf synth -q --model quad9 --cameras $* --lights 42 --size 128 --zstd 0 -o $@
$(B)/bench/speed-%.ptlf: $(B)/ptlf
	@mkdir -p $(dir $@)
	$(B)/ptlf synth -q --model paper --cameras $* --lights 42 --size 128 --zstd 0 -o $@
bench-view-speed: $(B)/ptlf $(B)/bench/view_speed $(B)/bench/view_speed_generic \
                  $(foreach n,$(VIEW_SPEED_CAMS),$(B)/bench/speed-$(n).ptlf $(B)/bench/speed-q9-$(n).ptlf)
	@echo "== novel view speed, 512x512 (runtime -O3 -march=native; callgrind: generic x86-64)"
	@for n in $(VIEW_SPEED_CAMS); do for m in "" q9-; do \
	  f=$(B)/bench/speed-$$m$$n.ptlf; echo "-- $$f"; \
	  $(B)/bench/view_speed $$f --size 512 || exit 1; \
	  if command -v valgrind >/dev/null; then \
	    valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file=$(B)/bench/callgrind.view-$$m$$n \
	      $(B)/bench/view_speed_generic $$f --size 512 --views 20 --callgrind >/dev/null 2>$(B)/bench/callgrind.view-$$m$$n.log || exit 1; \
	    c=$$(sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' $(B)/bench/callgrind.view-$$m$$n.log); \
	    echo "  callgrind: $$(( c / 20 / 1000000 )) M instructions per frame, $$(( c / 20 / 262144 )) per pixel"; \
	  fi; \
	done; done

$(B)/bench/img_compare: bench/img_compare.c $(B)/libptlf_encoder.a
	@mkdir -p $(dir $@)
	$(CC) -std=c11 -O2 $(ENC_INC) -o $@ $< $(B)/libptlf_encoder.a $(ENC_LIBS)

# Novel views of acquired meshes against OSMesa renders of the meshes.
# Every mesh of MESHES with UVs or that can get them (bench/mesh_views_all.sh:
# the torus only, with a message, when the folder is absent).
MESHES ?= ../shared/data/meshes
MESH_VIEW_COUNTS ?= 12 42 162
.PHONY: bench-mesh-views
bench: bench-mesh-views
bench-mesh-views: $(B)/ptlf $(B)/bench/img_compare
	@B=$(B) sh bench/mesh_views_all.sh $(MESHES) "$(MESH_VIEW_COUNTS)"

# How far fewer probes could take the novel views: instructions per pixel
# with the background and the depth search given by an oracle
# (bench/view_oracle.sh; not part of `make bench`).
.PHONY: bench-view-oracle
bench-view-oracle: $(B)/ptlf $(B)/libptlf_encoder.a \
                   $(foreach n,$(or $(CAMS),42),$(B)/bench/speed-$(n).ptlf $(B)/bench/speed-q9-$(n).ptlf)
	@B=$(B) sh bench/view_oracle.sh $(or $(CAMS),42)

# The working tree's novel-view speed against git revision REV's, side by
# side in one run (`make bench-view-vs REV=3d52fe8`).
.PHONY: bench-view-vs
bench-view-vs: $(B)/ptlf $(B)/libptlf_encoder.a
	@if [ -z "$(REV)" ]; then echo "bench-view-vs: say REV=<git revision>"; exit 2; fi
	@sh bench/view_speed_vs.sh $(REV) $(or $(CAMS),42)

# Error budget at the acquisition cameras (no view synthesis).
$(B)/bench/acq_budget: bench/acq_budget.c bench/bench_common.h $(B)/libptlf_encoder.a $(RT_BENCH_NATIVE)
	$(CC) -std=c11 -O2 -D_GNU_SOURCE $(ENC_INC) -o $@ bench/acq_budget.c \
	    $(B)/libptlf_encoder.a $(RT_BENCH_NATIVE) $(ENC_LIBS) -lpthread

.PHONY: bench-budget
bench-budget: $(B)/bench/acq_budget
	@$(B)/bench/acq_budget --cameras 42 --size 128

# The ceiling of a mesh light field's novel views: each acquisition camera
# relit against the direct render of that camera (no view synthesis).
$(B)/bench/mesh_budget: bench/mesh_budget.c bench/budget_common.h bench/bench_common.h $(B)/libptlf_encoder.a $(RT_BENCH_NATIVE)
	$(CC) -std=c11 -O2 -D_GNU_SOURCE $(ENC_INC) -o $@ bench/mesh_budget.c \
	    $(B)/libptlf_encoder.a $(RT_BENCH_NATIVE) $(ENC_LIBS) -lpthread

.PHONY: bench-mesh-budget
bench: bench-mesh-budget
bench-mesh-budget: $(B)/bench/mesh_budget
	@$(B)/bench/mesh_budget builtin --cameras 42 --size 128
	@if [ -r $(MESHES)/demosthenes-low-res.drc ]; then \
	    $(B)/bench/mesh_budget $(MESHES)/demosthenes-low-res.drc --uv spherical --cameras 42 --size 128; \
	else echo "bench-mesh-budget: $(MESHES) absent, bust skipped"; fi

# Issue 14's split of the remaining error at the acquisition cameras:
# per-pixel models in double precision (quadratic on lit samples, horizon,
# cast-shadow visibility in compact forms from dense shadow-map queries)
# against the paper's model, at the novel lights of bench-mesh-budget.
$(B)/bench/model_budget: bench/model_budget.c bench/budget_common.h bench/bench_common.h $(B)/libptlf_encoder.a $(RT_BENCH_NATIVE)
	$(CC) -std=c11 -O2 -D_GNU_SOURCE $(ENC_INC) -o $@ bench/model_budget.c \
	    $(B)/libptlf_encoder.a $(RT_BENCH_NATIVE) $(ENC_LIBS) -lpthread

MODEL_BUDGET_ARGS ?= --cameras 42 --size 128 --every 3
.PHONY: bench-model-budget
bench-model-budget: $(B)/bench/model_budget
	@$(B)/bench/model_budget builtin $(MODEL_BUDGET_ARGS)
	@if [ -r $(MESHES)/demosthenes-low-res.drc ]; then \
	    $(B)/bench/model_budget $(MESHES)/demosthenes-low-res.drc --uv spherical $(MODEL_BUDGET_ARGS); \
	    $(B)/bench/model_budget $(MESHES)/car.drc --flip-v $(MODEL_BUDGET_ARGS); \
	else echo "bench-model-budget: $(MESHES) absent, bust and car skipped"; fi

# Issue 18: the README's two full-size encodes as 4 Slurm array tasks plus
# the merge, each against its one-run encode (cmp). About 45 minutes on a
# 2-core machine; needs root (a one-node cluster of its own).
.PHONY: bench-slurm
bench-slurm: $(B)/ptlf
	@sh tools/deps.sh slurm
	ONE_RUN=1 sh bench/slurm_bench.sh 4 builtin --cameras 642 --lights 42 --size 256
	ONE_RUN=1 sh bench/slurm_bench.sh 4 builtin --cameras 162 --lights 162 --size 512

# Source-format readers (encoder/rti) on ../shared/data: read MB/s, sizes.
$(B)/bench/rti_read_bench: bench/rti_read_bench.c $(B)/libptlf_encoder.a
	@mkdir -p $(dir $@)
	$(CC) -std=c11 -D_DEFAULT_SOURCE -O2 $(ENC_INC) -o $@ $< $(B)/libptlf_encoder.a -lcjson -ljpeg -lm -lzstd

.PHONY: bench-rti
bench: bench-rti
bench-rti: $(B)/bench/rti_read_bench $(B)/ptlf
	@echo "== encoder/rti readers (best of 5)"
	@$(B)/bench/rti_read_bench ../shared 5
	@echo "== ptlf import of each source: container size and time"
	@sh bench/rti_import_bench.sh $(B)/ptlf ../shared

# Profile 4 (spec 1.2 §16): relight of a 512x512 image in each basis the
# importers write, side by side with a memcpy of its planes, the per-light
# prepare, and callgrind instructions per pixel of the generic build
# (4 frames minus 0 frames, prepare included).
$(B)/bench/image_bench_native: bench/image_bench.c tests/unit/p4_file.h tests/unit/p3_file.h $(RT_BENCH_NATIVE)
	$(CC) $(BENCH_CFLAGS) -o $@ $(filter-out %.h,$^) -lzstd -lm
$(B)/bench/image_bench_generic: bench/image_bench.c tests/unit/p4_file.h tests/unit/p3_file.h $(RT_BENCH_GENERIC)
	$(CC) $(BENCH_CFLAGS) -o $@ $(filter-out %.h,$^) -lzstd -lm

.PHONY: bench-relight-image
bench: bench-relight-image
bench-relight-image: $(B)/bench/image_bench_native $(B)/bench/image_bench_generic
	@echo "== profile 4 relight, -O3 -march=native"
	@$(B)/bench/image_bench_native
	@$(B)/bench/image_bench_native --prepare
	@echo "== profile 4 relight, -O3 generic x86-64"
	@$(B)/bench/image_bench_generic
	@command -v valgrind >/dev/null || { echo "bench-relight-image: no valgrind"; exit 0; }; \
	for c in 0 1 2 3 4 5; do \
	  valgrind --tool=callgrind --callgrind-out-file=$(B)/bench/callgrind.im4 \
	    $(B)/bench/image_bench_generic --callgrind $$c 4 >$(B)/bench/im.out 2>$(B)/bench/callgrind.im4.log || exit 1; \
	  valgrind --tool=callgrind --callgrind-out-file=$(B)/bench/callgrind.im0 \
	    $(B)/bench/image_bench_generic --callgrind $$c 0 >/dev/null 2>$(B)/bench/callgrind.im0.log || exit 1; \
	  t4=$$(sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' $(B)/bench/callgrind.im4.log); \
	  t0=$$(sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' $(B)/bench/callgrind.im0.log); \
	  echo "callgrind (generic build), $$(sed 's/relit 4 frames of //' $(B)/bench/im.out): $$(( (t4 - t0) * 100 / (4*512*512) )) / 100 instructions per pixel"; \
	done

# Where novel views lose against the acquisition cameras relit (issue 15):
# bench/view_diag.c on the light fields of bench-mesh-views (LF_CACHE,
# made there when missing) for the torus, the bust and the car, 42 cameras
# 256x256 as the README's figures; contact sheets in $(B)/view-diag/.
VIEW_DIAG_CACHE ?= $(B)/lfcache
VIEW_DIAG_ARGS ?= --every 7 --test-lights 20
.PHONY: bench-view-diag
bench-view-diag: $(B)/ptlf $(B)/bench/img_compare $(B)/bench/view_diag
	@mkdir -p $(B)/view-diag/torus $(B)/view-diag/bust $(B)/view-diag/car
	@export B=$(B) LF_CACHE=$(VIEW_DIAG_CACHE) SIZE=256 OUT=256; \
	DIAG_OPTS="$(VIEW_DIAG_ARGS) --sheets $(B)/view-diag/torus" sh bench/view_diag.sh builtin "" 42; \
	if [ -r $(MESHES)/car.drc ]; then \
	  DIAG_OPTS="$(VIEW_DIAG_ARGS) --sheets $(B)/view-diag/bust" sh bench/view_diag.sh $(MESHES)/demosthenes-low-res.drc "--uv spherical" 42; \
	  DIAG_OPTS="$(VIEW_DIAG_ARGS) --sheets $(B)/view-diag/car" sh bench/view_diag.sh $(MESHES)/car.drc --flip-v 42; \
	else echo "bench-view-diag: $(MESHES) absent, bust and car skipped"; fi
$(B)/bench/view_diag: bench/view_diag.c bench/budget_common.h bench/bench_common.h tests/unit/ref_render.h $(B)/libptlf_encoder.a $(RT_BENCH_NATIVE)
	$(CC) -std=c11 -O2 -D_GNU_SOURCE -Wall -Wextra $(ENC_INC) -Itests/unit -o $@ bench/view_diag.c \
	    $(B)/libptlf_encoder.a $(RT_BENCH_NATIVE) $(ENC_LIBS) -lpthread
