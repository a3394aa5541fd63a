/*
 * open_container.h - map a .ptlf file and open it with the runtime, with a
 * message a person can act on when it fails.
 */
#ifndef PTLF_OPEN_CONTAINER_H
#define PTLF_OPEN_CONTAINER_H

#include <stddef.h>
#include "ptlf.h"

typedef struct container {
    const char *path;
    const uint8_t *data;
    size_t size;
    void *ws;
    ptlf_decoder dec;
} container;

/* 0 on success; otherwise prints "ptlf: PATH: ..." to stderr and returns
 * the status (or PTLF_E_IO when the file cannot be read). */
int container_open(container *c, const char *path);
void container_close(container *c);

/* "LUMF camera 3" or "CAMS" for an index entry, into buf. */
const char *chunk_label(ptlf_decoder *d, uint32_t index, char *buf, size_t cap);

/* Prints "ptlf: PATH: message (where)" for a status from d. */
void report_status(container *c, const char *what, ptlf_status s);

#endif
