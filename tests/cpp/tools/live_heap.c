/* LD_PRELOAD live-heap counter: the bytes a process holds in malloc blocks right now (each
 * block's malloc_usable_size, added when it is handed out and taken off when it is freed), the
 * number of such blocks, and the calls so far. The figures live in a shared file
 * (OPENRAL_LIVE_HEAP_FILE, struct LiveHeap below), so another process reads them at any moment
 * without stopping this one: the live-heap test and bench/soak.py tell a leak (live bytes grow)
 * from fragmentation (RSS grows, live bytes do not).
 *
 * operator new and MuJoCo's and Mesa's C allocations all come through malloc & co., so this sees
 * the whole process. Blocks handed out before the constructor opened the file are not in the
 * count; a reader looks at differences between two moments, never at the absolute figure. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <malloc.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>

#include "live_heap.h"

void * __libc_malloc(size_t);
void * __libc_calloc(size_t, size_t);
void * __libc_realloc(void *, size_t);
void * __libc_memalign(size_t, size_t);
void __libc_free(void *);

static struct LiveHeap * heap;

__attribute__((constructor)) static void open_live_heap(void)
{
  const char * path = getenv("OPENRAL_LIVE_HEAP_FILE");
  if (path == NULL) return;
  const int fd = open(path, O_RDWR | O_CREAT, 0644);
  if (fd < 0) return;
  if (ftruncate(fd, sizeof(struct LiveHeap)) != 0) {
    close(fd);
    return;
  }
  void * p = mmap(NULL, sizeof(struct LiveHeap), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  close(fd);
  if (p == MAP_FAILED) return;
  struct LiveHeap * h = (struct LiveHeap *)p;
  h->pid = (uint64_t)getpid();
  __atomic_store_n(&heap, h, __ATOMIC_RELEASE);
}

/// Block `p` counted in (sign +1, an allocation) or out (-1, a free).
static inline void account(void * p, int64_t sign)
{
  struct LiveHeap * h = __atomic_load_n(&heap, __ATOMIC_ACQUIRE);
  if (h == NULL || p == NULL) return;
  const int64_t n = (int64_t)malloc_usable_size(p);
  __atomic_fetch_add(&h->bytes, sign * n, __ATOMIC_RELAXED);
  if (n < LIVE_HEAP_SMALL) __atomic_fetch_add(&h->small_bytes, sign * n, __ATOMIC_RELAXED);
  __atomic_fetch_add(&h->blocks, sign, __ATOMIC_RELAXED);
  __atomic_fetch_add(sign > 0 ? &h->allocations : &h->frees, 1, __ATOMIC_RELAXED);
}

static inline void taken(void * p) { account(p, 1); }
static inline void given_back(void * p) { account(p, -1); }

void * malloc(size_t n)
{
  void * p = __libc_malloc(n);
  taken(p);
  return p;
}

void * calloc(size_t n, size_t s)
{
  void * p = __libc_calloc(n, s);
  taken(p);
  return p;
}

void * realloc(void * old, size_t n)
{
  if (old == NULL) return malloc(n);
  if (n == 0) {
    free(old);
    return NULL;
  }
  /* The old block's size is read before realloc may move or free it. */
  struct LiveHeap * h = __atomic_load_n(&heap, __ATOMIC_ACQUIRE);
  const int64_t before = h ? (int64_t)malloc_usable_size(old) : 0;
  void * p = __libc_realloc(old, n);
  if (h != NULL && p != NULL) {
    const int64_t after = (int64_t)malloc_usable_size(p);
    __atomic_fetch_add(&h->bytes, after - before, __ATOMIC_RELAXED);
    __atomic_fetch_add(
        &h->small_bytes,
        (after < LIVE_HEAP_SMALL ? after : 0) - (before < LIVE_HEAP_SMALL ? before : 0),
        __ATOMIC_RELAXED);
    __atomic_fetch_add(&h->allocations, 1, __ATOMIC_RELAXED);
  }
  return p;
}

void free(void * p)
{
  given_back(p);
  __libc_free(p);
}

void * memalign(size_t a, size_t n)
{
  void * p = __libc_memalign(a, n);
  taken(p);
  return p;
}

void * aligned_alloc(size_t a, size_t n) { return memalign(a, n); }

int posix_memalign(void ** out, size_t a, size_t n)
{
  void * p = memalign(a, n);
  if (p == NULL) return ENOMEM;
  *out = p;
  return 0;
}

void * valloc(size_t n) { return memalign((size_t)sysconf(_SC_PAGESIZE), n); }

void * pvalloc(size_t n)
{
  const size_t page = (size_t)sysconf(_SC_PAGESIZE);
  return memalign(page, (n + page - 1) / page * page);
}
