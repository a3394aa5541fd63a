/*
 * fuzz_container.h - what the files of the container fuzz target share
 * (fuzz_container.c: the entry point, the parameter trailer and the two
 * decoders; fuzz_container_oracle.c: file-free calls, index and accessor
 * oracles; fuzz_container_decode.c: chunk decoding against a reference;
 * fuzz_container_relight.c: cameras and relight against a reference
 * relight; fuzz_container_io.c: zero copy, verify, failing readers).
 */
#ifndef PTLF_FUZZ_CONTAINER_H
#define PTLF_FUZZ_CONTAINER_H

#include "fuzz_common.h"

/* Per-input work caps: keep executions fast. */
#define CAP_CHUNKS 512u            /* index entries walked */
#define CAP_CHUNK_RAW (1u << 20)   /* bytes of one decoded chunk */
#define CAP_DECODE_TOTAL (6u << 20) /* bytes decoded per input */
#define CAP_CAMERAS 256u           /* camera records checked */
#define CAP_RELIT_CAMERAS 3u       /* cameras decoded and relit */
#define CAP_CAMERA_BUF (4u << 20)  /* ptlf_decode_camera buffer */
#define CAP_RELIT_PIXELS (1u << 17) /* relit pixels per input */
#define CAP_LIGHTS 1024u
#define CAP_REOPENS 24

/* ------------------------------------------------------------------ */
/* Parameters (trailer bytes at fixed offsets; missing bytes are 0).   */

#define M_FIXUPS 7u       /* FZ_FIX_* bits */
#define M_KEEP_TRAILER 8u /* container = whole input (R8 path) */
#define M_NO_CRC 16u      /* PTLF_DECODE_NO_CRC */
#define M_TRUNCATE 32u    /* cut `trunc` bytes off the container */
#define M_FAULTS 64u      /* a third, failing reader */
#define M_LIMITS 128u     /* apply the limit fields */

#define L_CAMERAS 1u
#define L_DIMS 2u
#define L_CHUNKS 4u
#define L_IO_BLOCK 8u
#define L_NO_ZSTD 16u
#define L_WORKSPACE 32u
#define L_INVALID 64u
#define L_IO_ANY 128u

#define R_FLIP_BACK 1u  /* has_back argument opposite to the file */
#define R_PARAM_TAU 2u  /* tau from the trailer instead of the file */
#define R_SHORT_STRIDE 4u
#define R_BAD_FORMAT 8u

typedef struct params {
    uint8_t mode, trunc, limit_bits, ws_mode, relight_bits, fmt;
    uint16_t fault_at, tau, row0, rows, key_cap, value_cap;
    uint8_t stride_slack, dst_slack;
    uint32_t extra_camera, cambuf_shrink;
    ptlf_mode_params mp; /* for ptlf_relight_rows_mode */
    int32_t light[3];
    ptlf_limits lim;
    int lim_valid;
} params;


/* ------------------------------------------------------------------ */
/* Decoders.                                                           */

typedef struct ctx {
    const uint8_t *file;
    size_t size;
    params p;
    uint32_t flags; /* decode flags */
    ptlf_decoder dm, dr;
    fz_reader rd;
    uint8_t *wsm, *wsr;
    size_t ws_size;
    ptlf_info info;
    ptlf_status open_status;
    int reopens;
    uint64_t decoded;
    uint64_t relit;
} ctx;

/* Both decoders usable again (after a sticky error), within the cap;
 * strict: both in the same state. A call that failed with a file error
 * must have made it sticky. (fuzz_container.c) */
int healthy_as(ctx *c, int strict);
#define healthy(c) healthy_as((c), 1)
void check_sticky(ptlf_decoder *d, ptlf_status s, const char *what);

/* The checks LLVMFuzzerTestOneInput runs, one file each group. */
void check_static_api(void);                                /* _oracle.c */
void check_accessors(ctx *c);
void file_dims(const ctx *c, uint32_t i, uint64_t *w, uint64_t *h);
void check_chunks(ctx *c);                                  /* _decode.c */
void check_cameras(ctx *c);                                 /* _relight.c */
void check_prepare_any(const uint8_t *data, size_t size, const params *p);
/* Profile 3 (spec 1.1 §15, fuzz_container_model.c): R31-R34 and MODL's
 * chunk presence on an accepted file, from its bytes; a camera's planes
 * and relight against a §15.5 reference; the §9.1 light of the
 * reference relight (fuzz_container_relight.c). */
void oracle_model(const ctx *c);
/* Profile 4 (spec 1.2 §16, fuzz_container_image.c): R35-R37, the BTAB /
 * CHRM presence and LUMQ's length from the file's bytes; camera 0's
 * planes and relight. */
void oracle_image(const ctx *c);
void check_image_camera(ctx *c, uint32_t ci, const ptlf_planes *pm,
                        const ptlf_planes *pr);
void check_model_camera(ctx *c, uint32_t ci, const ptlf_planes *pm,
                        const ptlf_planes *pr);
void ref_light_q14(const int32_t L[3], int64_t l[3]);
/* What the reference relights share (fuzz_container_relight.c): spec
 * §2's rshr(x, n) = floor(x / 2^n + 1/2), rshr(x, 0) = x; and one
 * prepared camera's rows against a reference pixel function: the whole
 * image from the memory and the reader decoder's planes (the same bytes),
 * RGB888 and RGB565, every pixel equal to ref's, and a strip from the
 * trailer's rows equal to the same rows of the whole image. `what` names
 * the profile in the messages. */
int64_t fz_rshr(int64_t x, unsigned n);
typedef void (*fz_ref_pixel)(const void *arg, size_t q, uint8_t rgb[3]);
void check_relit_rows(ctx *c, const char *what, uint32_t ci,
                      const ptlf_relight_setup *s, const ptlf_planes *pm,
                      const ptlf_planes *pr, const int32_t L[3],
                      fz_ref_pixel ref, const void *arg);
/* A global chunk from the file's own index (its stored bytes and length,
 * for the RAW and X2 chunks the oracles read), NULL and 0 when absent.
 * (fuzz_container_oracle.c) */
const uint8_t *fz_global_chunk(const ctx *c, uint32_t type, uint64_t *len);
void check_in_place(ctx *c);                                /* _io.c */
void check_verify(ctx *c);
void check_faults(ctx *c);

#endif
