/*
 * status.c - names and messages of the frozen status codes (spec §11).
 * Switches rather than a table of pointers: a pointer table needs load-time
 * relocation (.data.rel.ro) in position-independent builds, and the runtime
 * keeps no writable data at all.
 */
#include "ptlf.h"

const char *ptlf_status_name(ptlf_status s)
{
    switch (s) {
    case PTLF_OK:
        return "PTLF_OK";
    case PTLF_E_ARGUMENT:
        return "PTLF_E_ARGUMENT";
    case PTLF_E_IO:
        return "PTLF_E_IO";
    case PTLF_E_LIMIT:
        return "PTLF_E_LIMIT";
    case PTLF_E_WORKSPACE:
        return "PTLF_E_WORKSPACE";
    case PTLF_E_BUFFER:
        return "PTLF_E_BUFFER";
    case PTLF_E_UNSUPPORTED:
        return "PTLF_E_UNSUPPORTED";
    case PTLF_E_STATE:
        return "PTLF_E_STATE";
    case PTLF_E_TRUNCATED:
        return "PTLF_E_TRUNCATED";
    case PTLF_E_SIGNATURE:
        return "PTLF_E_SIGNATURE";
    case PTLF_E_VERSION:
        return "PTLF_E_VERSION";
    case PTLF_E_HEADER_CRC:
        return "PTLF_E_HEADER_CRC";
    case PTLF_E_RESERVED:
        return "PTLF_E_RESERVED";
    case PTLF_E_HEADER:
        return "PTLF_E_HEADER";
    case PTLF_E_FILE_SIZE:
        return "PTLF_E_FILE_SIZE";
    case PTLF_E_LAYOUT:
        return "PTLF_E_LAYOUT";
    case PTLF_E_INDEX_CRC:
        return "PTLF_E_INDEX_CRC";
    case PTLF_E_CHUNK_UNKNOWN:
        return "PTLF_E_CHUNK_UNKNOWN";
    case PTLF_E_CHUNK_ORDER:
        return "PTLF_E_CHUNK_ORDER";
    case PTLF_E_CODEC:
        return "PTLF_E_CODEC";
    case PTLF_E_CHUNK_LENGTH:
        return "PTLF_E_CHUNK_LENGTH";
    case PTLF_E_CHUNK_MISSING:
        return "PTLF_E_CHUNK_MISSING";
    case PTLF_E_CHUNK_CRC:
        return "PTLF_E_CHUNK_CRC";
    case PTLF_E_CAMERA:
        return "PTLF_E_CAMERA";
    case PTLF_E_LIGHTS:
        return "PTLF_E_LIGHTS";
    case PTLF_E_TOPOLOGY:
        return "PTLF_E_TOPOLOGY";
    case PTLF_E_METADATA:
        return "PTLF_E_METADATA";
    case PTLF_E_ZSTD_FRAME:
        return "PTLF_E_ZSTD_FRAME";
    case PTLF_E_ZSTD_DATA:
        return "PTLF_E_ZSTD_DATA";
    case PTLF_E_PADDING:
        return "PTLF_E_PADDING";
    case PTLF_E_MODEL:
        return "PTLF_E_MODEL";
    }
    return "PTLF_E_?";
}

const char *ptlf_status_message(ptlf_status s)
{
    switch (s) {
    case PTLF_OK:
        return "success";
    case PTLF_E_ARGUMENT:
        return "invalid argument";
    case PTLF_E_IO:
        return "read callback failed";
    case PTLF_E_LIMIT:
        return "file exceeds a limit set by the caller";
    case PTLF_E_WORKSPACE:
        return "workspace too small or misaligned";
    case PTLF_E_BUFFER:
        return "output buffer too small";
    case PTLF_E_UNSUPPORTED:
        return "feature not built in, or data not usable in place";
    case PTLF_E_STATE:
        return "decoder is not open";
    case PTLF_E_TRUNCATED:
        return "file is truncated";
    case PTLF_E_SIGNATURE:
        return "not a .ptlf file (identifier mismatch, or text-mode damage)";
    case PTLF_E_VERSION:
        return "unsupported major version";
    case PTLF_E_HEADER_CRC:
        return "header checksum mismatch";
    case PTLF_E_RESERVED:
        return "a reserved field is not zero";
    case PTLF_E_HEADER:
        return "invalid header field";
    case PTLF_E_FILE_SIZE:
        return "file is longer than its header says (trailing bytes)";
    case PTLF_E_LAYOUT:
        return "chunk offsets or lengths do not match the prescribed layout";
    case PTLF_E_INDEX_CRC:
        return "index checksum mismatch";
    case PTLF_E_CHUNK_UNKNOWN:
        return "unknown or misplaced chunk type";
    case PTLF_E_CHUNK_ORDER:
        return "index entries out of order or duplicated";
    case PTLF_E_CODEC:
        return "codec or filter not allowed";
    case PTLF_E_CHUNK_LENGTH:
        return "wrong chunk length";
    case PTLF_E_CHUNK_MISSING:
        return "a required chunk is missing";
    case PTLF_E_CHUNK_CRC:
        return "chunk checksum mismatch";
    case PTLF_E_CAMERA:
        return "invalid camera record";
    case PTLF_E_LIGHTS:
        return "invalid light model";
    case PTLF_E_TOPOLOGY:
        return "invalid camera-sphere topology";
    case PTLF_E_METADATA:
        return "invalid metadata";
    case PTLF_E_ZSTD_FRAME:
        return "zstd frame breaks the format's rules";
    case PTLF_E_ZSTD_DATA:
        return "zstd data is corrupt";
    case PTLF_E_PADDING:
        return "padding byte is not zero";
    case PTLF_E_MODEL:
        return "bad model";
    }
    return "unknown status";
}
