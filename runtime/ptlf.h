/*
 * ptlf.h - the embeddable .ptlf decoder and relighter.
 *
 * C99. No heap, no floating point, no global state, no stdio. The caller
 * owns every buffer: the decoder object, a workspace whose size depends only
 * on limits the caller sets (ptlf_workspace_size), and the output planes.
 * The container format is specified in spec/ptlf-format.md; section numbers
 * below (§n) and rule numbers (Rn) refer to it.
 *
 * Errors travel in the return value (ptlf_status). Errors caused by the
 * file are sticky: after one, every call on the same decoder returns it
 * again until the decoder is opened anew.
 *
 * Build options: define PTLF_NO_ZSTD to compile out zstd decoding (chunks
 * stored with codec ZSTD then give PTLF_E_UNSUPPORTED, unless the caller
 * supplies a decompressor with ptlf_set_zstd_hook). PTLF_ZSTD_HOOK=1 or 0
 * compiles the hook in or out; the default is 1, and 0 with PTLF_NO_ZSTD
 * (devices without zstd pay nothing; the browser build uses
 * -DPTLF_NO_ZSTD -DPTLF_ZSTD_HOOK=1).
 *
 * PTLF_MODEL=1 (the default) compiles in profile 3 LIGHT_FIELD_MODEL
 * (spec 1.1 §15): ptlf_open_* open and validate it (R31-R34), cameras
 * relight by §15.5 and the renderer draws it. -DPTLF_MODEL=0 leaves it
 * out: ptlf_open_* then refuse every profile 3 file with
 * PTLF_E_UNSUPPORTED once phase A (R1-R10) has passed (R10a), so a
 * damaged file still gets the status of its damage; the paper-only device
 * build pays nothing for it. Define PTLF_MODEL the same way for the
 * runtime and the code that includes this header.
 *
 * PTLF_IMAGE_MODEL=1 (the default when PTLF_MODEL is 1) compiles in
 * profile 4 IMAGE_MODEL (spec 1.2 §16): ptlf_open_* validate it (R35-R37),
 * ptlf_relight_prepare_camera computes its per-light weights (§16.5-§16.8)
 * and ptlf_relight_rows relights it. -DPTLF_IMAGE_MODEL=0 (the default
 * with -DPTLF_MODEL=0) refuses profile 4 files with PTLF_E_UNSUPPORTED
 * after phase A (R10a). Define it the same way for the runtime and the
 * code that includes this header (ptlf_relight_setup's size depends on it).
 */
#ifndef PTLF_H
#define PTLF_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define PTLF_VERSION_MAJOR 1
#define PTLF_VERSION_MINOR 0
#define PTLF_LIBRARY_VERSION "0.1.0"

/* Status codes: values are frozen (spec §11). */
typedef enum ptlf_status {
    PTLF_OK = 0,
    PTLF_E_ARGUMENT = 1,
    PTLF_E_IO = 2,
    PTLF_E_LIMIT = 3,
    PTLF_E_WORKSPACE = 4,
    PTLF_E_BUFFER = 5,
    PTLF_E_UNSUPPORTED = 6,
    PTLF_E_STATE = 7,
    PTLF_E_TRUNCATED = 10,
    PTLF_E_SIGNATURE = 11,
    PTLF_E_VERSION = 12,
    PTLF_E_HEADER_CRC = 13,
    PTLF_E_RESERVED = 14,
    PTLF_E_HEADER = 15,
    PTLF_E_FILE_SIZE = 16,
    PTLF_E_LAYOUT = 17,
    PTLF_E_INDEX_CRC = 18,
    PTLF_E_CHUNK_UNKNOWN = 19,
    PTLF_E_CHUNK_ORDER = 20,
    PTLF_E_CODEC = 21,
    PTLF_E_CHUNK_LENGTH = 22,
    PTLF_E_CHUNK_MISSING = 23,
    PTLF_E_CHUNK_CRC = 24,
    PTLF_E_CAMERA = 25,
    PTLF_E_LIGHTS = 26,
    PTLF_E_TOPOLOGY = 27,
    PTLF_E_METADATA = 28,
    PTLF_E_ZSTD_FRAME = 29,
    PTLF_E_ZSTD_DATA = 30,
    PTLF_E_PADDING = 31,
    PTLF_E_MODEL = 32 /* spec 1.1: R31; 1.2: R35-R37 */
} ptlf_status;

/* "PTLF_E_CHUNK_CRC" for PTLF_E_CHUNK_CRC; "PTLF_E_?" for unknown values. */
const char *ptlf_status_name(ptlf_status s);
/* One sentence in English, e.g. "chunk checksum mismatch". */
const char *ptlf_status_message(ptlf_status s);

/* Format constants (spec §4-§6). */
#define PTLF_HEADER_SIZE 64u
#define PTLF_INDEX_ENTRY_SIZE 40u
#define PTLF_CAMERA_RECORD_SIZE 144u
#define PTLF_ALIGNMENT 64u
#define PTLF_MAX_CAMERAS 16384u
#define PTLF_MAX_DIMENSION 8192u
#define PTLF_MAX_CHUNKS 131072u
#define PTLF_GLOBAL 0xFFFFFFFFu /* camera field of a global chunk */
#define PTLF_DEPTH_NONE 0xFFFFu /* depth sentinel: no surface */

#define PTLF_PROFILE_LIGHT_FIELD 1u
#define PTLF_PROFILE_PTM_2D 2u
#define PTLF_PROFILE_LIGHT_FIELD_MODEL 3u /* spec 1.1 §15 */
#define PTLF_PROFILE_IMAGE_MODEL 4u       /* spec 1.2 §16 */
#define PTLF_FLAG_HAS_BACK 1u
#define PTLF_FLAG_HAS_DEPTH 2u
#define PTLF_PROJ_PLANAR 0u
#define PTLF_PROJ_PARABOLIC 1u
#define PTLF_CODEC_RAW 0u
#define PTLF_CODEC_ZSTD 1u
#define PTLF_FILTER_NONE 0u
#define PTLF_FILTER_ROW_DELTA 1u

#define PTLF_FOURCC(a, b, c, d)                                                \
    ((uint32_t)(uint8_t)(a) | ((uint32_t)(uint8_t)(b) << 8) |                  \
     ((uint32_t)(uint8_t)(c) << 16) | ((uint32_t)(uint8_t)(d) << 24))
#define PTLF_CHUNK_CAMS PTLF_FOURCC('C', 'A', 'M', 'S')
#define PTLF_CHUNK_LGHT PTLF_FOURCC('L', 'G', 'H', 'T')
#define PTLF_CHUNK_TOPO PTLF_FOURCC('T', 'O', 'P', 'O')
#define PTLF_CHUNK_META PTLF_FOURCC('M', 'E', 'T', 'A')
#define PTLF_CHUNK_LUMF PTLF_FOURCC('L', 'U', 'M', 'F')
#define PTLF_CHUNK_LUMB PTLF_FOURCC('L', 'U', 'M', 'B')
#define PTLF_CHUNK_CHRM PTLF_FOURCC('C', 'H', 'R', 'M')
#define PTLF_CHUNK_DPTH PTLF_FOURCC('D', 'P', 'T', 'H')
/* spec 1.1 §15: profile 3's global chunks and per-camera planes */
#define PTLF_CHUNK_MODL PTLF_FOURCC('M', 'O', 'D', 'L')
#define PTLF_CHUNK_QUAN PTLF_FOURCC('Q', 'U', 'A', 'N')
#define PTLF_CHUNK_VDIR PTLF_FOURCC('V', 'D', 'I', 'R')
#define PTLF_CHUNK_LUMQ PTLF_FOURCC('L', 'U', 'M', 'Q')
#define PTLF_CHUNK_HNRM PTLF_FOURCC('H', 'N', 'R', 'M')
#define PTLF_CHUNK_VISB PTLF_FOURCC('V', 'I', 'S', 'B')
/* spec 1.2 §16: profile 4's global chunks */
#define PTLF_CHUNK_QLIN PTLF_FOURCC('Q', 'L', 'I', 'N')
#define PTLF_CHUNK_BTAB PTLF_FOURCC('B', 'T', 'A', 'B')
#define PTLF_CHUNK_SRCF PTLF_FOURCC('s', 'r', 'c', 'f') /* ancillary, §16.9 */

/* Profile 4's bases, layouts and limits (spec 1.2 §16.1, §16.3). */
#define PTLF_BASIS_QUAD9 1u
#define PTLF_BASIS_PTM6 2u
#define PTLF_BASIS_HSH 3u
#define PTLF_BASIS_SH 4u
#define PTLF_BASIS_RBF 16u
#define PTLF_BASIS_BILINEAR 17u
#define PTLF_LAYOUT_LUM 0u
#define PTLF_LAYOUT_RGB 1u
#define PTLF_LAYOUT_MRGB 2u
#define PTLF_IMAGE_PLANES_MAX 48u /* P */
#define PTLF_BTAB_RBF_MAX 4096u   /* N for RBF */
#define PTLF_BTAB_GRID_MAX 64u    /* G for BILINEAR */

#ifndef PTLF_MODEL
#define PTLF_MODEL 1
#endif
/* 1 when ptlf_open_* open profile 3 files (PTLF_MODEL=1); 0 when they
 * refuse them with PTLF_E_UNSUPPORTED after phase A (R10a), so that a
 * conformance runner checks the vectors' status_without_profile3 lines. */
#define PTLF_OPENS_PROFILE_MODEL PTLF_MODEL
#define PTLF_MODEL_K_MAX 9 /* coefficients of the QUAD9 basis */
#ifndef PTLF_IMAGE_MODEL
#define PTLF_IMAGE_MODEL PTLF_MODEL
#endif
/* 1 when ptlf_open_* open profile 4 files (PTLF_IMAGE_MODEL=1). */
#define PTLF_OPENS_PROFILE_IMAGE PTLF_IMAGE_MODEL

/* Limits the caller sets. A file beyond them is refused with PTLF_E_LIMIT.
 * The workspace size depends on these alone, never on the file. */
typedef struct ptlf_limits {
    uint32_t max_cameras;  /* 1 .. PTLF_MAX_CAMERAS */
    uint32_t max_width;    /* 1 .. PTLF_MAX_DIMENSION */
    uint32_t max_height;   /* 1 .. PTLF_MAX_DIMENSION */
    uint32_t max_chunks;   /* 3 .. PTLF_MAX_CHUNKS */
    uint32_t io_block;     /* staging bytes for reads: 512 .. 1 MiB */
    uint32_t use_zstd;     /* 1: reserve workspace for zstd; 0: refuse ZSTD chunks */
} ptlf_limits;

/* Everything at the format maximum, io_block 4096, zstd on when built in. */
void ptlf_limits_default(ptlf_limits *lim);

/* Workspace bytes needed for these limits (0 when the limits are invalid).
 * Alignment: the workspace pointer must be aligned to 8 bytes. */
size_t ptlf_workspace_size(const ptlf_limits *lim);

/* Read callback for storage that is not memory-mapped: copy len bytes at
 * offset into dst; return 0 on success, anything else on failure. */
typedef int (*ptlf_read_fn)(void *user, uint64_t offset, void *dst, size_t len);

/* A zstd frame decompressor supplied by the caller (see ptlf_set_zstd_hook):
 * decompress the one zstd frame frame[0 .. frame_len) into dst, which has
 * room for exactly raw_length bytes. Return 0 only when the frame decoded to
 * exactly raw_length bytes (and its content checksum matched, if it has
 * one); anything else is a failure. The runtime has checked the frame
 * header, the block walk and every block header first (spec §7); the hook
 * must refuse the faults inside compressed blocks: corrupt contents, and a
 * block that decodes to more than the frame's Block_Maximum_Size
 * (min(window, 128 KiB); a whole-frame decoder can check it by decoding
 * growing prefixes of the frame). It must not keep frame or dst. */
typedef int (*ptlf_zstd_fn)(void *user, const uint8_t *frame,
                            size_t frame_len, uint8_t *dst,
                            size_t raw_length);

/* The decoder object: place it anywhere (static, stack). Its fields are
 * private; use the functions below. */
typedef struct ptlf_decoder {
    /* first, as ptlf_info lays them out: ptlf_get_info copies them at once */
    uint16_t version_major, version_minor;
    uint32_t profile, flags, camera_count, chunk_count;
    uint64_t file_size;
    uint16_t tau_q14;
    uint32_t light_count, triangle_count, meta_count;
    const uint8_t *mem;
    size_t mem_size;
    ptlf_read_fn read;
    void *user;
    uint8_t *ws;
    size_t ws_size;
    ptlf_limits lim;
    uint32_t state;
    ptlf_status sticky;
    uint32_t err_chunk;
    uint64_t cams_offset, lght_offset, topo_offset, meta_offset;
    uint64_t meta_length;
    /* profile 3 (§15): MODL's basis, coef_count, horizon, visibility; the
     * QUAN and VDIR chunks; VDIR's direction and triangle counts */
    uint8_t model[4];
    uint64_t quan_offset, vdir_offset;
    uint32_t vdir_count, vdir_triangles;
#if PTLF_IMAGE_MODEL
    /* profile 4 (§16): MODL's layout and min_lz_q14, P; QLIN and BTAB
     * (its sample count N, grid G, rbf_k_q16 K) */
    uint8_t layout;
    uint8_t planes;
    uint16_t min_lz_q14;
    uint64_t qlin_offset, btab_offset;
    uint32_t btab_count, btab_grid, btab_k_q16;
#endif
    ptlf_zstd_fn zstd_fn; /* ptlf_set_zstd_hook */
    void *zstd_user;
} ptlf_decoder;

/* Open a file held in memory (memory-mapped, or in execute-in-place
 * flash). Raw chunks can then be used in place. Validates header, index and
 * global chunks (spec phases A-C). data must stay valid while d is used. */
ptlf_status ptlf_open_memory(ptlf_decoder *d, const uint8_t *data, size_t size,
                             const ptlf_limits *lim, void *ws, size_t ws_size);

/* Open a file read through a callback; size is the file's actual size. */
ptlf_status ptlf_open_reader(ptlf_decoder *d, ptlf_read_fn read, void *user,
                             uint64_t size, const ptlf_limits *lim, void *ws,
                             size_t ws_size);

/* Decompress ZSTD chunks with fn (called as fn(user, ...)) instead of the
 * built-in zstd: a hardware decoder, the device's own zstd, or JavaScript
 * in a browser. Call it after a successful open (open clears it); fn NULL
 * goes back to the built-in zstd. With a hook set the runtime still checks
 * every frame rule of spec §7 itself before calling fn (R28: header, and a
 * walk of the block headers that must end exactly at stored_length;
 * reserved block types and oversized blocks are R29), so statuses do not
 * depend on the hook; a hook failure is PTLF_E_ZSTD_DATA (R29, sticky).
 * The hook works whatever lim.use_zstd says and needs no workspace. The
 * frame: for ptlf_open_memory files, the stored bytes in place; for
 * ptlf_open_reader files, read into the end of the caller's buffer, so
 * ptlf_decode_chunk's dst_size must then be at least raw_length +
 * stored_length (ptlf_camera_buffer_size counts this). PTLF_E_UNSUPPORTED
 * when the hook is compiled out (PTLF_ZSTD_HOOK=0). */
ptlf_status ptlf_set_zstd_hook(ptlf_decoder *d, ptlf_zstd_fn fn, void *user);

/* Where the last file error was found: index entry number, or PTLF_GLOBAL
 * when it was not in an index entry or chunk. */
uint32_t ptlf_error_chunk(const ptlf_decoder *d);

typedef struct ptlf_info {
    uint16_t version_major, version_minor;
    uint32_t profile, flags;
    uint32_t camera_count, chunk_count;
    uint64_t file_size;
    uint16_t tau_q14;
    uint32_t light_count, triangle_count, meta_count;
} ptlf_info;

ptlf_status ptlf_get_info(ptlf_decoder *d, ptlf_info *info);

/* The per-pixel model of a profile 3 file (spec 1.1 §15.1, §15.3): the
 * MODL fields and VDIR's counts. All zero for profiles 1 and 2 (basis 0
 * is the paper's front/back pair, quantised in CAMS). Profile 4 (spec
 * 1.2 §16.1, §16.3): basis (PTLF_BASIS_*), coef_count k, layout
 * (PTLF_LAYOUT_*), min_lz_q14, the plane count P, and BTAB's N, G, K. */
typedef struct ptlf_model_info {
    uint32_t basis, coef_count, horizon, visibility;
    uint32_t direction_count, vdir_triangle_count; /* 0 without VDIR */
    uint32_t layout, min_lz_q14, plane_count;      /* profile 4 */
    uint32_t sample_count, grid, rbf_k_q16;        /* profile 4 with BTAB */
} ptlf_model_info;

/* Profile 4's QLIN record i (spec 1.2 §16.2; i < P, or P + 3 for LUM). */
ptlf_status ptlf_get_qlin(ptlf_decoder *d, uint32_t i, int32_t *scale_q24,
                          int32_t *offset_q24);

ptlf_status ptlf_get_model(ptlf_decoder *d, ptlf_model_info *m);

/* A camera record (spec §6.1). Index 0 of scale/bias is front, 1 back. */
typedef struct ptlf_camera {
    uint32_t width, height;
    uint32_t projection;
    uint32_t extent_q16;
    int32_t position_q16[3];
    int32_t axis_q30[3][3]; /* axis_q30[0] = x axis, [1] = y, [2] = z */
    int32_t depth_near_q16, depth_far_q16;
    uint32_t scale_q24[2][6];
    int16_t bias[2][6];
} ptlf_camera;

ptlf_status ptlf_get_camera(ptlf_decoder *d, uint32_t camera, ptlf_camera *cam);

/* Acquisition light i (camera frame, q14) and its use flags (spec §6.2). */
ptlf_status ptlf_get_light(ptlf_decoder *d, uint32_t i, int16_t dir_q14[3],
                           uint8_t *use);

/* Camera-sphere triangle i (spec §6.3). */
ptlf_status ptlf_get_triangle(ptlf_decoder *d, uint32_t i, uint16_t cams[3]);

/* Metadata entry i (spec §6.4), copied out. key gets a terminating NUL
 * (key_cap >= 256 always suffices); value is not terminated. Lengths are
 * reported even when the buffers are too small (then PTLF_E_BUFFER). */
ptlf_status ptlf_get_meta(ptlf_decoder *d, uint32_t i, char *key,
                          size_t key_cap, uint8_t *value, size_t value_cap,
                          uint32_t *key_len, uint32_t *value_len);

/* An index entry (spec §5). */
typedef struct ptlf_chunk {
    uint32_t index; /* entry number */
    uint32_t type, camera;
    uint32_t codec, filter;
    uint32_t crc;
    uint64_t offset, stored_length, raw_length;
} ptlf_chunk;

ptlf_status ptlf_get_chunk(ptlf_decoder *d, uint32_t index, ptlf_chunk *c);
/* Find the chunk of a type in a camera's group (PTLF_GLOBAL: global group).
 * PTLF_E_ARGUMENT when there is none. O(log chunk_count) reads. */
ptlf_status ptlf_find_chunk(ptlf_decoder *d, uint32_t camera, uint32_t type,
                            ptlf_chunk *c);

#define PTLF_DECODE_NO_CRC 1u /* skip rule R27 (for speed) */

/* Decode a chunk into dst (at least raw_length bytes): read, check CRC,
 * decompress, unfilter (spec §7). */
ptlf_status ptlf_decode_chunk(ptlf_decoder *d, const ptlf_chunk *c, void *dst,
                              size_t dst_size, uint32_t flags);

/* Zero copy: the raw bytes of a RAW/NONE chunk of a memory-opened file.
 * PTLF_E_UNSUPPORTED when the chunk is compressed or filtered, or the file
 * was opened through a reader. Checks the CRC unless PTLF_DECODE_NO_CRC. */
ptlf_status ptlf_chunk_in_place(ptlf_decoder *d, const ptlf_chunk *c,
                                const uint8_t **data, uint32_t flags);

/* The decoded planes of one camera (spec §6.5, §15.4); depth is
 * little-endian. Profiles 1 and 2 have lum_front (and lum_back), profile
 * 3 lum_model (and horizon, visibility as MODL names them); the others
 * are NULL. */
typedef struct ptlf_planes {
    uint32_t width, height;
    const uint8_t *lum_front; /* 6 * width * height */
    const uint8_t *lum_back;  /* 6 * width * height, or NULL */
    const uint8_t *chroma;    /* 3 * width * height */
    const uint8_t *depth_le;  /* 2 * width * height, or NULL */
    const uint8_t *lum_model;  /* LUMQ: k * width * height */
    const uint8_t *horizon;    /* HNRM: 2 * width * height, or NULL */
    const uint8_t *visibility; /* VISB: D * ceil(width / 8) * height, or NULL */
} ptlf_planes;

/* Bytes of buffer ptlf_decode_camera needs for a camera (worst case: all
 * planes copied). */
ptlf_status ptlf_camera_buffer_size(ptlf_decoder *d, uint32_t camera,
                                    size_t *size);

/* Decode all planes of a camera. Raw planes of a memory-opened file are
 * used in place; the others are decoded into buf. */
ptlf_status ptlf_decode_camera(ptlf_decoder *d, uint32_t camera,
                               ptlf_planes *planes, uint8_t *buf,
                               size_t buf_size, uint32_t flags);

/* Full check of the parts open does not check: every chunk's CRC and zstd
 * frame header, and all padding (spec R27, R28, R30), for every chunk of
 * every profile (profile 3's LUMQ, HNRM, VISB included). It does not
 * decompress: decode every chunk to check R29 too. */
ptlf_status ptlf_verify(ptlf_decoder *d);

/* ---- Relighting (spec §9) ---- */

typedef enum ptlf_pixel_format {
    PTLF_RGB888 = 0, /* 3 bytes R, G, B */
    PTLF_RGB565 = 1  /* native-endian uint16 */
} ptlf_pixel_format;

/* Per-light constants for one camera: weights already folded with scales,
 * monomials, the hemisphere blend (or profile 3's basis) and the biases. */
typedef struct ptlf_relight_setup {
    int32_t wf[6], wb[6]; /* F_k and B_k of spec §9.3 */
    int32_t k;            /* -sum F_k*bf_k - sum B_k*bb_k; profile 3:
                           * -sum W_j*b_j, low 32 bits */
    uint8_t use_front, use_back;
    uint16_t alpha_q14;             /* back weight of the blend (Eq. 10) */
    int16_t lx_q14, ly_q14, lz_q14; /* the normalised light */
    /* profile 3 (spec 1.1 §15.5), set by ptlf_relight_prepare_camera */
    uint8_t model;      /* 0: §9 (wf, wb); 1: §15.5 (w below) */
    uint8_t horizon, visibility;
    uint8_t vis_all;    /* no VDIR triangle holds the light: V = 16384 */
    /* builds with SIMD kernels (runtime/simd.h): the row kernel that
     * ptlf_relight_prepare chose once, 2 the run-time AVX2 one, 1 the
     * build's own; 0 (a setup filled in by hand) asks the CPU on every
     * ptlf_relight_rows call (cpuid: microseconds in a virtual machine) */
    uint8_t simd;
    int32_t w[PTLF_MODEL_K_MAX]; /* W_j */
    uint16_t omega[3];  /* the visibility triangle's weights */
    uint16_t dir[3];    /* and its directions e0..e2 */
#if PTLF_IMAGE_MODEL
    /* profile 4 (spec 1.2 §16.8), model 2: the light's weights W and
     * constants K after its shift e (F = 40 - e fraction bits). iw[p] for
     * LUM and RGB (plane p feeds channel p / k), iw[ch * P + p] for MRGB;
     * cs, co: the CHRM planes' QLIN records (LUM) */
    uint8_t layout, shift_e, planes, coef_count;
    int32_t ik[3];
    int32_t cs[3], co[3];
    int32_t iw[3 * PTLF_IMAGE_PLANES_MAX];
#endif
} ptlf_relight_setup;

/* Prepare a light (Lx, Ly, Lz) in the camera frame, |component| <= 2^24,
 * for a camera of a profile 1 or 2 file (spec §9.1-9.3). has_back: the
 * file's HAS_BACK flag. Sets s->model = 0. */
ptlf_status ptlf_relight_prepare(const ptlf_camera *cam, uint32_t has_back,
                                 uint16_t tau_q14, const int32_t light[3],
                                 ptlf_relight_setup *s);

/* Prepare a light for camera `camera` of an open file of any profile:
 * profiles 1 and 2 as ptlf_relight_prepare with the file's record, flags
 * and tau; profile 3 by §15.5 (the camera's QUAN records, the visibility
 * triangle of VDIR that holds the light: one pass over VDIR's triangles,
 * read through the decoder); profile 4 by §16.5-§16.8 (QLIN, and for the
 * sampled bases BTAB, read in place or a record at a time through the
 * decoder: a few passes over its samples). */
ptlf_status ptlf_relight_prepare_camera(ptlf_decoder *d, uint32_t camera,
                                        const int32_t light[3],
                                        ptlf_relight_setup *s);

/* Relight rows row0 .. row0+rows-1 of a camera into dst, stride bytes
 * apart (spec §9.4-9.5; §15.5 when s->model is 1; §16.8 when s->model is
 * 2, a profile 4 setup: p->lum_model holds the P planes, p->chroma the
 * CHRM planes for layout LUM and may be NULL otherwise). */
ptlf_status ptlf_relight_rows(const ptlf_relight_setup *s,
                              const ptlf_planes *p, uint32_t row0,
                              uint32_t rows, ptlf_pixel_format fmt, void *dst,
                              size_t stride);

/* ---- RTI viewer enhancement modes (informative, not bit-exact) ---- */

typedef enum ptlf_mode {
    PTLF_MODE_DEFAULT = 0,      /* spec §9, the same as ptlf_relight_rows */
    PTLF_MODE_DIFFUSE_GAIN = 1, /* steepen the polynomial about its normal */
    PTLF_MODE_SPECULAR = 2,     /* Blinn-Phong highlight from the normal */
    PTLF_MODE_NORMALS = 3       /* the normal as colour, (n + 1) / 2 */
} ptlf_mode;

typedef struct ptlf_mode_params {
    uint32_t mode;     /* ptlf_mode */
    uint32_t gain_q8;  /* diffuse gain, 256..2560 (1.0..10.0); default 2.0 */
    uint32_t kd_q14;   /* specular: diffuse weight, default 0.4 */
    uint32_t ks_q14;   /* specular: specular weight, default 0.7 */
    uint32_t exponent; /* specular exponent, 1..1000, default 75 */
} ptlf_mode_params;

void ptlf_mode_defaults(ptlf_mode_params *mp);

/* Relight rows in a mode. The normal is that of the polynomial's maximum
 * (RTIViewer's calculateNormal): per pixel one division and one square
 * root, so these modes run several times slower than §9. Profile 3
 * setups (s->model = 1): PTLF_MODE_DEFAULT is ptlf_relight_rows (§15.5);
 * the other modes are defined on the paper's biquadratic and return
 * PTLF_E_UNSUPPORTED (QUAD9 has no closed-form maximum). */
ptlf_status ptlf_relight_rows_mode(const ptlf_relight_setup *s,
                                   const ptlf_camera *cam,
                                   const ptlf_planes *p,
                                   const ptlf_mode_params *mp, uint32_t row0,
                                   uint32_t rows, ptlf_pixel_format fmt,
                                   void *dst, size_t stride);

/* A world direction (q16) into a camera's frame (q16): (w.x, w.y, w.z). */
void ptlf_world_to_camera(const ptlf_camera *cam, const int32_t world_q16[3],
                          int32_t cam_q16[3]);

/* ---- Novel views (paper §5.2) ---- */

/* A view: eye, look-at target and up vector in world coordinates (q16,
 * |component| < 2^22, i.e. 64 units), the light as a world direction
 * (towards the light, any length, |component| <= 2^24), the vertical field
 * of view as tan(fov/2) in q16 (656 .. 6553600, i.e. 0.01 .. 100), the
 * image size, and the colour of pixels that see no object. The eye must be
 * outside the camera sphere (PTLF_E_UNSUPPORTED otherwise). */
typedef struct ptlf_view {
    int32_t eye_q16[3], target_q16[3], up_q16[3];
    int32_t light_q16[3];
    uint32_t tan_half_fov_q16;
    uint32_t width, height;
    uint8_t background[3];
} ptlf_view;

/* The renderer: a plain struct with private fields. It keeps `slots`
 * cameras resident (least recently used first out); a view needs the three
 * cameras of a camera-sphere triangle at a time, so slots >= 3. A renderer
 * is used by one thread at a time; threads rendering strips of the same
 * frame each use their own renderer and workspace over the same decoder. */
typedef struct ptlf_renderer {
    ptlf_decoder *dec;
    void *cams, *tris, *slots;
    size_t slot_buffer;
    uint32_t slot_count, in_place_only, camera_count, triangle_count;
    uint32_t has_back, state, frame, clock, last_tri;
    uint16_t tau_q14;
    int32_t sphere_q16, object_q16;
    int32_t eye[3], fwd[3], right[3], up[3], light_q16[3];
    uint8_t background[3];
    uint32_t width, height, tan_q16;
    int64_t pixel_step_q32; /* tan(fov/2) / height */
    int32_t cull_q12[3];  /* bounding-sphere culling (render.c view_cull) */
    int64_t cull_c2_q24;
    int prev_hit;
    int64_t prev_t;
    /* statistics: camera loads, background pixels, pixels found by
     * refinement and by marching */
    uint32_t loads, misses, refined, marched;
    ptlf_status sticky;
} ptlf_renderer;

/* Workspace bytes for a renderer: camera geometry and triangles for
 * lim->max_cameras, and `slots` resident cameras. in_place_only: the file
 * is memory-opened with raw planes used in place, so slots need no plane
 * buffers (the tiny-RAM configuration); compressed planes are then refused
 * with PTLF_E_UNSUPPORTED. 0 when the arguments are invalid. */
size_t ptlf_render_workspace_size(const ptlf_limits *lim, uint32_t slots,
                                  uint32_t in_place_only);
/* The same for an open file: what ptlf_render_init will ask of it. Equal
 * to the above for profiles 1 and 2 (and whenever in_place_only); larger
 * for a profile 3 file whose cameras carry visibility bit planes (16 bytes
 * a pixel plus D/8, D its VDIR directions), which the limits alone do not
 * tell: ptlf_render_init refuses such a file with PTLF_E_WORKSPACE in a
 * workspace sized by the limits. 0 when the arguments are invalid. */
size_t ptlf_render_workspace_size_for(ptlf_decoder *d, uint32_t slots,
                                      uint32_t in_place_only);

/* Bind a renderer to an open LIGHT_FIELD or LIGHT_FIELD_MODEL decoder
 * (profile 3: taps relit by §15.5; PTLF_E_UNSUPPORTED for
 * files without depth or topology, or with a camera whose extent_q16 is
 * under its width/256 or height/256: at most 32, a field of view under
 * 0.06 degrees, which no camera sphere uses). The workspace must be
 * 64-byte aligned. */
ptlf_status ptlf_render_init(ptlf_renderer *r, ptlf_decoder *d, void *ws,
                             size_t ws_size, uint32_t slots,
                             uint32_t in_place_only);

/* Set the view and light for the following ptlf_render_rows calls.
 * PTLF_E_ARGUMENT for degenerate vectors, sizes over PTLF_MAX_DIMENSION,
 * and fields of view whose vertical or horizontal half angle has a
 * tangent under 0.01 or over 100; PTLF_E_UNSUPPORTED for an eye inside
 * the camera sphere. */
ptlf_status ptlf_render_set_view(ptlf_renderer *r, const ptlf_view *v);

/* Render rows row0 .. row0+rows-1 of the view into dst (stride bytes
 * between rows). Not bit-exact across implementations (spec §8.3). */
ptlf_status ptlf_render_rows(ptlf_renderer *r, uint32_t row0, uint32_t rows,
                             ptlf_pixel_format fmt, void *dst, size_t stride);

/* CRC-32C (spec §2) of len bytes, continuing from crc (start with 0). */
uint32_t ptlf_crc32c(uint32_t crc, const void *data, size_t len);

#ifdef __cplusplus
}
#endif
#endif
