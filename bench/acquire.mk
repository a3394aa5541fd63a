# bench/acquire.mk - `make bench-acquire`: acquisition time by stage, bytes
# per camera-pixel and peak memory of `ptlf encode` on the built-in scene
# (bench/acquire_bench.c). Included by the top Makefile; part of `make bench`.

$(B)/bench/acquire_bench: bench/acquire_bench.c $(B)/libptlf_encoder.a $(B)/libptlf.a $(ENC_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(ENC_CFLAGS) -o $@ $< $(B)/libptlf_encoder.a $(B)/libptlf.a $(ENC_LIBS)

.PHONY: bench-acquire
bench: bench-acquire

bench-acquire: $(B)/bench/acquire_bench
	MESA_SHADER_CACHE_DISABLE=true $(B)/bench/acquire_bench
