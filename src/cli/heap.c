#define _DEFAULT_SOURCE /* sbrk, madvise */
#include "heap.h"

#include <malloc.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>

enum {
  HUGE_PAGE = 2 << 20,          /* a transparent huge page on x86-64, and on arm64 with 4 kB pages */
  HEAP_MAP_THRESHOLD = 32 << 20 /* the largest glibc's own threshold grows to on 64-bit systems */
};

int sc_cli_heap_prefer_huge_pages(void) {
  /* Move the break to one page below a huge-page boundary lo, so that the heap's new memory
   * starts there (glibc takes a break another caller moved) and glibc's chunk headers of the
   * block below land in that page. The heap above lo must be untouched when it is advised:
   * a 2 MB range touched before the advice keeps its 4 kB pages. */
  const long pagesize = sysconf(_SC_PAGESIZE);
  char *const end0 = sbrk(0);
  if (end0 == (void *)-1 || pagesize <= 0 || pagesize > HUGE_PAGE / 2) return 0;
  const uintptr_t page = (uintptr_t)pagesize;
  const uintptr_t lo = ((uintptr_t)end0 + page + HUGE_PAGE - 1) & ~(uintptr_t)(HUGE_PAGE - 1);
  if (sbrk((intptr_t)(lo - page - (uintptr_t)end0)) == (void *)-1) return 0;
  /* Blocks glibc would map one by one (from 128 kB: KLU's factors among them) come from the
   * heap, and freed memory stays there: a freed map would be faulted in anew by the next
   * allocation of its size. */
  if (!mallopt(M_MMAP_THRESHOLD, HEAP_MAP_THRESHOLD) || !mallopt(M_TRIM_THRESHOLD, 1 << 30)) return 0;
  /* Grow the heap by one block just below the threshold and free it: glibc writes only its
   * header (below lo) and the next chunk's at its end, so the advice covers the whole block
   * but the 2 MB range of that end, 30 MB. (calloc then clears what it hands out of it by
   * writing: glibc takes only memory just added to the heap for zero.) Where the break
   * cannot grow that far the heap grows as it needs, with 4 kB pages. */
  const size_t block = HEAP_MAP_THRESHOLD - 2 * page;
  char *const grow = malloc(block);
  if (!grow) return 0;
  const uintptr_t start = (uintptr_t)grow, hi = (start + block) & ~(uintptr_t)(HUGE_PAGE - 1);
  char *const end1 = sbrk(0);
  free(grow);
  /* The block must have come from the break moved above (not from a map glibc fell back on
   * when the break could not grow): then [lo, hi) is this heap and nothing else. */
  if (start > lo || end1 == (void *)-1 || (uintptr_t)end1 < start + block || hi <= lo) return 0;
  return madvise((void *)lo, hi - lo, MADV_HUGEPAGE) == 0;
}
