/* The three string.h functions the kernels and the stage code call, for the freestanding
 * bare-metal build (defined in bg_spike_main.c; there is no C library there). */
#ifndef BG_BAREMETAL_STRING_H
#define BG_BAREMETAL_STRING_H
#include <stddef.h>
void *memcpy(void *d, const void *s, size_t n);
void *memmove(void *d, const void *s, size_t n);
void *memset(void *d, int v, size_t n);
#endif
