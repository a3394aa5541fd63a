/*
 * jpeg_err.h - libjpeg's error manager as the encoder uses it (image_io.c
 * reads JPEG images, encoder/rti/relight_jpeg.c reads and writes relight's
 * planes): an error is a longjmp to the caller's setjmp, whose message
 * libjpeg formats, and warnings (premature end of data, corrupt entropy
 * data) are counted instead of printed.
 */
#ifndef PTLF_JPEG_ERR_H
#define PTLF_JPEG_ERR_H

#include <setjmp.h>
#include <stdio.h>
#include <string.h>

#include <jpeglib.h>

typedef struct jerr {
    struct jpeg_error_mgr mgr;
    jmp_buf jump;
    int warnings;
} jerr;

static inline void jerr_exit(j_common_ptr ci) { longjmp(((jerr *)ci->err)->jump, 1); }

static inline void jerr_message(j_common_ptr ci, int level)
{
    if (level < 0) /* a warning */
        ((jerr *)ci->err)->warnings++;
}

/* e's manager, for the struct's err field: e zeroed, the handlers above. */
static inline struct jpeg_error_mgr *jerr_init(jerr *e)
{
    struct jpeg_error_mgr *m;
    memset(e, 0, sizeof *e);
    m = jpeg_std_error(&e->mgr);
    m->error_exit = jerr_exit;
    m->emit_message = jerr_message;
    return m;
}

#endif
