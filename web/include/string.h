/* string.h for the WebAssembly build (no C library): the two functions the
 * runtime uses, defined in web/ptlf_web.c. */
#ifndef PTLF_WEB_STRING_H
#define PTLF_WEB_STRING_H
#include <stddef.h>
void *memcpy(void *d, const void *s, size_t n);
void *memset(void *d, int c, size_t n);
#endif
