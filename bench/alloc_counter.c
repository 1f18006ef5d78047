/* LD_PRELOAD heap-call counter for bench/run_all.py: every malloc/calloc/realloc/memalign of the
 * process increments a counter that lives in a shared file (OPENRAL_ALLOC_COUNT_FILE, 8 bytes),
 * so the benchmark reads it at any moment without stopping the process. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>

void * __libc_malloc(size_t);
void * __libc_calloc(size_t, size_t);
void * __libc_realloc(void *, size_t);
void * __libc_memalign(size_t, size_t);

static volatile uint64_t * counter;

__attribute__((constructor)) static void open_counter(void)
{
  const char * path = getenv("OPENRAL_ALLOC_COUNT_FILE");
  if (path == NULL) return;
  const int fd = open(path, O_RDWR | O_CREAT, 0644);
  if (fd < 0 || ftruncate(fd, sizeof(uint64_t)) != 0) return;
  void * p = mmap(NULL, sizeof(uint64_t), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  close(fd);
  if (p != MAP_FAILED) counter = (volatile uint64_t *)p;
}

static inline void count(void)
{
  if (counter) __atomic_fetch_add(counter, 1, __ATOMIC_RELAXED);
}

void * malloc(size_t n)
{
  count();
  return __libc_malloc(n);
}
void * calloc(size_t n, size_t s)
{
  count();
  return __libc_calloc(n, s);
}
void * realloc(void * p, size_t n)
{
  count();
  return __libc_realloc(p, n);
}
void * memalign(size_t a, size_t n)
{
  count();
  return __libc_memalign(a, n);
}
void * aligned_alloc(size_t a, size_t n)
{
  count();
  return __libc_memalign(a, n);
}
int posix_memalign(void ** out, size_t a, size_t n)
{
  count();
  *out = __libc_memalign(a, n);
  return *out ? 0 : ENOMEM;
}
