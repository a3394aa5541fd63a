# web/web.mk - ptlf in the browser (issue 17), included by the top Makefile.
#
#   make web        build/web/: ptlf.wasm (scalar) and ptlf-simd.wasm
#                   (-msimd128) from runtime/*.c, ptlf.js, viewer.js,
#                   index.html and zstddec.mjs (from npm)
#   make test-web   node --test web/test/*.test.mjs: the conformance vectors
#                   through both .wasm builds, and the page in headless
#                   chromium against `ptlf view` / `ptlf relight`, byte for byte
#   make bench-web  frames/s in headless chromium against the native
#                   runtime (novel views of the paper's model and of
#                   quad9, profile 4 relights of HSH9 RGB and RBF MRGB
#                   k=27, in one run), module sizes, time to first image
#
# The runtime is compiled as it is, with -DPTLF_NO_ZSTD -DPTLF_ZSTD_HOOK=1
# and the profile 3 and 4 models compiled in (-DPTLF_MODEL=1
# -DPTLF_IMAGE_MODEL=1, the defaults of runtime/ptlf.h, stated here so that
# a changed default cannot drop them; web/ptlf_web.c refuses to build
# without them): web/ptlf_web.c opens, relights and renders profiles 1, 2
# and 3 (spec 1.1 §15, LIGHT_FIELD_MODEL) and relights profile 4 (spec 1.2
# §16, IMAGE_MODEL: PTM6, HSH, SH, QUAD9, RBF, BILINEAR in LUM, RGB or
# MRGB) as the native tool does. And linked with LTO:
# the module is one artifact, and calls between the renderer's files
# (render.c, render_depth.c, render_rows.c) are real calls in WebAssembly
# (novel views 5.1 -> 7.4 frames/s under node, one run).
#
# zstd frames are decompressed by zstddec (libzstd in WebAssembly) through
# ptlf_set_zstd_hook. npm packages come from web/package-lock.json (npm ci).

WEB_B := $(B)/web
WASM_CC ?= $(CLANG)
WASM_FLAGS := --target=wasm32 -ffreestanding -nostdlib -O3 -flto -mbulk-memory \
    $(RT_WARN) -DPTLF_NO_ZSTD -DPTLF_ZSTD_HOOK=1 -DPTLF_MODEL=1 -DPTLF_IMAGE_MODEL=1 \
    -Iweb/include -Iruntime \
    -Wl,--no-entry -Wl,--strip-all -Wl,--gc-sections
WEB_C := web/ptlf_web.c web/include/string.h
WEB_STATIC := web/index.html web/viewer.js web/ptlf.js
NPM_STAMP := web/node_modules/.ptlf-npm-ci

.PHONY: web test-web bench-web

web: $(WEB_B)/ptlf.wasm $(WEB_B)/ptlf-simd.wasm $(WEB_STATIC:web/%=$(WEB_B)/%) $(WEB_B)/zstddec.mjs

$(WEB_B)/ptlf.wasm: $(RT_SRC) $(RT_HDR) $(WEB_C) web/web.mk
	@mkdir -p $(dir $@)
	$(WASM_CC) $(WASM_FLAGS) -o $@ $(RT_SRC) web/ptlf_web.c

$(WEB_B)/ptlf-simd.wasm: $(RT_SRC) $(RT_HDR) $(WEB_C) web/web.mk
	@mkdir -p $(dir $@)
	$(WASM_CC) $(WASM_FLAGS) -msimd128 -o $@ $(RT_SRC) web/ptlf_web.c

$(WEB_STATIC:web/%=$(WEB_B)/%): $(WEB_B)/%: web/%
	@mkdir -p $(dir $@)
	cp $< $@

# npm ci from the committed lock file, again whenever it changes.
$(NPM_STAMP): web/package.json web/package-lock.json
	cd web && npm ci --no-audit --no-fund --loglevel=error
	@touch $@

$(WEB_B)/zstddec.mjs: $(NPM_STAMP)
	@mkdir -p $(dir $@)
	cp web/node_modules/zstddec/dist/zstddec.mjs $@

test-web: web $(B)/ptlf
	cd web && PTLF=../$(B)/ptlf PTLF_WEB=../$(WEB_B) PTLF_SHARED=$${PTLF_SHARED:-../../shared} \
	    node --test --test-concurrency=1 test/

bench-web: web $(B)/ptlf $(B)/bench/view_speed $(B)/bench/view_speed_generic $(B)/bench/relight_bench_native $(B)/bench/relight_bench_generic \
           $(B)/bench/image_bench_native $(B)/bench/image_bench_generic \
           $(B)/bench/speed-42.ptlf $(B)/bench/speed-q9-42.ptlf
	cd web && PTLF=../$(B)/ptlf PTLF_WEB=../$(WEB_B) B=../$(B) node bench/bench_web.mjs
