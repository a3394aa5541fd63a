/*
 * status.c - names and messages of the frozen status codes (spec §11).
 */
#include "ptlf.h"

typedef struct status_text {
    ptlf_status code;
    const char *name;
    const char *message;
} status_text;

static const status_text status_texts[] = {
    {PTLF_OK, "PTLF_OK", "success"},
    {PTLF_E_ARGUMENT, "PTLF_E_ARGUMENT", "invalid argument"},
    {PTLF_E_IO, "PTLF_E_IO", "read callback failed"},
    {PTLF_E_LIMIT, "PTLF_E_LIMIT", "file exceeds a limit set by the caller"},
    {PTLF_E_WORKSPACE, "PTLF_E_WORKSPACE", "workspace too small or misaligned"},
    {PTLF_E_BUFFER, "PTLF_E_BUFFER", "output buffer too small"},
    {PTLF_E_UNSUPPORTED, "PTLF_E_UNSUPPORTED",
     "feature not built in, or data not usable in place"},
    {PTLF_E_STATE, "PTLF_E_STATE", "decoder is not open"},
    {PTLF_E_TRUNCATED, "PTLF_E_TRUNCATED", "file is truncated"},
    {PTLF_E_SIGNATURE, "PTLF_E_SIGNATURE",
     "not a .ptlf file (identifier mismatch, or text-mode damage)"},
    {PTLF_E_VERSION, "PTLF_E_VERSION", "unsupported major version"},
    {PTLF_E_HEADER_CRC, "PTLF_E_HEADER_CRC", "header checksum mismatch"},
    {PTLF_E_RESERVED, "PTLF_E_RESERVED", "a reserved field is not zero"},
    {PTLF_E_HEADER, "PTLF_E_HEADER", "invalid header field"},
    {PTLF_E_FILE_SIZE, "PTLF_E_FILE_SIZE",
     "file is longer than its header says (trailing bytes)"},
    {PTLF_E_LAYOUT, "PTLF_E_LAYOUT",
     "chunk offsets or lengths do not match the prescribed layout"},
    {PTLF_E_INDEX_CRC, "PTLF_E_INDEX_CRC", "index checksum mismatch"},
    {PTLF_E_CHUNK_UNKNOWN, "PTLF_E_CHUNK_UNKNOWN",
     "unknown or misplaced chunk type"},
    {PTLF_E_CHUNK_ORDER, "PTLF_E_CHUNK_ORDER",
     "index entries out of order or duplicated"},
    {PTLF_E_CODEC, "PTLF_E_CODEC", "codec or filter not allowed"},
    {PTLF_E_CHUNK_LENGTH, "PTLF_E_CHUNK_LENGTH", "wrong chunk length"},
    {PTLF_E_CHUNK_MISSING, "PTLF_E_CHUNK_MISSING", "a required chunk is missing"},
    {PTLF_E_CHUNK_CRC, "PTLF_E_CHUNK_CRC", "chunk checksum mismatch"},
    {PTLF_E_CAMERA, "PTLF_E_CAMERA", "invalid camera record"},
    {PTLF_E_LIGHTS, "PTLF_E_LIGHTS", "invalid light model"},
    {PTLF_E_TOPOLOGY, "PTLF_E_TOPOLOGY", "invalid camera-sphere topology"},
    {PTLF_E_METADATA, "PTLF_E_METADATA", "invalid metadata"},
    {PTLF_E_ZSTD_FRAME, "PTLF_E_ZSTD_FRAME",
     "zstd frame breaks the format's rules"},
    {PTLF_E_ZSTD_DATA, "PTLF_E_ZSTD_DATA", "zstd data is corrupt"},
    {PTLF_E_PADDING, "PTLF_E_PADDING", "padding byte is not zero"},
};

static const status_text *find(ptlf_status s)
{
    size_t i;
    for (i = 0; i < sizeof status_texts / sizeof status_texts[0]; i++)
        if (status_texts[i].code == s)
            return &status_texts[i];
    return 0;
}

const char *ptlf_status_name(ptlf_status s)
{
    const status_text *t = find(s);
    return t ? t->name : "PTLF_E_?";
}

const char *ptlf_status_message(ptlf_status s)
{
    const status_text *t = find(s);
    return t ? t->message : "unknown status";
}
