#ifndef OPENRAL_TESTS__LIVE_HEAP_H_
#define OPENRAL_TESTS__LIVE_HEAP_H_

/* The shared file of live_heap.c (LD_PRELOAD): what a reader maps to watch another process's
 * live heap. Little-endian 64-bit fields in this order; bench/soak.py reads them with
 * struct.unpack("<qqQQQq"). */

#include <stdint.h>

/* Below the smallest large buffer a node keeps in flight: a 128x128 rgb8 camera sample is 48 KiB,
 * and with 64 KiB as the bound the frames awaiting their reader on a loaded host counted. */
#define LIVE_HEAP_SMALL 4096 /* bytes */

struct LiveHeap
{
  int64_t bytes;        /* in live malloc blocks (usable size), since the counter started */
  int64_t blocks;       /* live malloc blocks, since the counter started */
  uint64_t allocations; /* malloc & co. calls (realloc included) */
  uint64_t frees;
  uint64_t pid;        /* the counted process: a reader can tell it mapped the right file */
  int64_t small_bytes; /* the part of `bytes` in blocks under LIVE_HEAP_SMALL: what a leak of one
                          small block per message grows, without the noise of large buffers in
                          flight (an image's sample, a frame's GL buffers) */
};

#endif /* OPENRAL_TESTS__LIVE_HEAP_H_ */
