/* The command line's heap (src/cli/heap.c): what it changes is what the
 * kernel and glibc report, so this reads /proc/self/smaps, the break and
 * where blocks land, in processes of its own (the call must come before
 * anything else allocates much, and it changes the whole process).
 *   - the advised region starts on a 2 MB boundary just above the heap's
 *     first page and holds most of the 32 MB the heap grew by; blocks of 1
 *     and 8 MB come from it, not from maps of their own;
 *   - where the kernel gives this process 2 MB pages for advised memory,
 *     every page of that region a program touched is a huge one (one
 *     touched before the advice would keep its 2 MB range in 4 kB pages);
 *   - under an address-space limit with no room for the 32 MB the call
 *     declines, and a program that fits under the limit still gets its
 *     memory;
 *   - with a mapping just above the break, so that glibc maps the block
 *     instead, the call declines and advises nothing anywhere.
 * Skipped (77) with another allocator than glibc's (sanitizers, valgrind)
 * and under an address-space limit of the caller's. */
#define _DEFAULT_SOURCE /* sbrk, MAP_FIXED_NOREPLACE */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli/heap.h"

#if defined(__SANITIZE_ADDRESS__)
#define SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SANITIZED 1
#endif
#endif
#ifndef SANITIZED
#define SANITIZED 0
#endif

static int failures;

static void check(int ok, const char *what) {
  printf("%s: %s\n", ok ? "ok" : "FAIL", what);
  if (!ok) failures++;
}

/* The smaps entry of the mapping that holds addr: its start, end, Rss and AnonHugePages (kB), and
 * whether its VmFlags carry "hg" (advised for huge pages). 0 if found. */
typedef struct {
  uintptr_t start, end;
  long rss_kb, huge_kb;
  int advised;
} mapping;

static int find_mapping(const void *addr, mapping *m) {
  FILE *f = fopen("/proc/self/smaps", "r");
  if (!f) return -1;
  char line[512];
  int in = 0, found = -1;
  while (fgets(line, sizeof line, f)) {
    unsigned long a, b;
    if (sscanf(line, "%lx-%lx ", &a, &b) == 2) { /* a mapping's first line; the others start with a name */
      if (in) break;
      in = (uintptr_t)addr >= a && (uintptr_t)addr < b;
      if (in) *m = (mapping){.start = a, .end = b}, found = 0;
      continue;
    }
    if (!in) continue;
    long kb;
    if (sscanf(line, "Rss: %ld kB", &kb) == 1) m->rss_kb = kb;
    if (sscanf(line, "AnonHugePages: %ld kB", &kb) == 1) m->huge_kb = kb;
    if (!strncmp(line, "VmFlags:", 8)) m->advised = strstr(line, " hg") != NULL;
  }
  fclose(f);
  return found;
}

/* The first line of a file, "" if it cannot be read. */
static void first_line(const char *path, char *s, int len) {
  FILE *f = fopen(path, "r");
  s[0] = 0;
  if (f) {
    if (!fgets(s, len, f)) s[0] = 0;
    fclose(f);
  }
}

/* The kernel has transparent huge pages at all (madvise then accepts the advice). */
static int thp_in_kernel(void) { return access("/sys/kernel/mm/transparent_hugepage/enabled", R_OK) == 0; }

/* The kernel gives this process 2 MB pages for advised memory: the mode is madvise or always,
 * its PMD page is 2 MB (not so on arm64 with 64 kB pages), the 2 MB size is not switched off
 * on its own (kernels from 6.8) and the process does not have THP disabled (prctl). */
static int huge_pages_here(void) {
  char s[256];
  first_line("/sys/kernel/mm/transparent_hugepage/enabled", s, sizeof s);
  if (!strstr(s, "[madvise]") && !strstr(s, "[always]")) return 0;
  first_line("/sys/kernel/mm/transparent_hugepage/hpage_pmd_size", s, sizeof s);
  if (s[0] && atol(s) != 2L << 20) return 0;
  first_line("/sys/kernel/mm/transparent_hugepage/hugepages-2048kB/enabled", s, sizeof s);
  if (strstr(s, "[never]")) return 0;
  FILE *f = fopen("/proc/self/status", "r");
  int disabled = 0, v;
  while (f && fgets(s, sizeof s, f))
    if (sscanf(s, "THP_enabled: %d", &v) == 1) disabled = v == 0;
  if (f) fclose(f);
  return !disabled;
}

/* How many mappings of this process carry the advice (hg in VmFlags). */
static int advised_mappings(void) {
  FILE *f = fopen("/proc/self/smaps", "r");
  char line[512];
  int k = 0;
  while (f && fgets(line, sizeof line, f))
    if (!strncmp(line, "VmFlags:", 8) && strstr(line, " hg")) k++;
  if (f) fclose(f);
  return k;
}

/* Where this process's brk heap starts ([heap] in /proc/self/maps), 0 if it has none. */
static uintptr_t heap_start(void) {
  FILE *f = fopen("/proc/self/maps", "r");
  char line[512];
  unsigned long a = 0, b;
  while (f && fgets(line, sizeof line, f))
    if (strstr(line, "[heap]") && sscanf(line, "%lx-%lx", &a, &b) == 2) break;
  if (f) fclose(f);
  return a;
}

/* malloc serves small blocks from the brk heap, as glibc's does (a sanitizer's or valgrind's
 * does not) */
static int glibc_heap(void) {
  void *const p = malloc(64);
  const uintptr_t lo = heap_start(), q = (uintptr_t)p;
  const int in = p && lo && q >= lo && q < (uintptr_t)sbrk(0);
  free(p);
  return in;
}

/* /proc/vmstat's count of huge page faults that fell back to 4 kB pages */
static long thp_fallbacks(void) {
  FILE *f = fopen("/proc/vmstat", "r");
  char line[128];
  long v = -1, x;
  while (f && fgets(line, sizeof line, f))
    if (sscanf(line, "thp_fault_fallback %ld", &x) == 1) v = x;
  if (f) fclose(f);
  return v;
}

/* In this process (fresh from fork): the advice and where blocks land; with the heap unused, or
 * with a block of 72 kB allocated and written before the call, as the C++ runtime's emergency
 * pool is before main. */
static int advised_heap(int used) {
  if (used) {
    char *const pool = malloc(72 << 10);
    if (!pool) return 1;
    memset(pool, 1, 72 << 10);
  }
  const uintptr_t page = (uintptr_t)sysconf(_SC_PAGESIZE), huge = 2u << 20;
  const uintptr_t brk0 = (uintptr_t)sbrk(0);
  const int taken = sc_cli_heap_prefer_huge_pages();
  const uintptr_t brk1 = (uintptr_t)sbrk(0);
  printf("break %#lx -> %#lx, advice %s\n", (unsigned long)brk0, (unsigned long)brk1, taken ? "taken" : "declined");
  if (!glibc_heap()) {
    printf("malloc is not glibc's brk heap here: not checked\n");
    return failures;
  }
  check(brk1 - brk0 >= (32u << 20) - 2 * page, "the heap grew by 32 MB");
  if (!thp_in_kernel()) {
    printf("a kernel without transparent huge pages: only the heap's growth is checked\n");
    return failures;
  }
  check(taken == 1, "the advice is taken where the kernel has transparent huge pages");
  char *const small = malloc(1 << 20), *const big = malloc(8 << 20);
  check(small && big, "1 and 8 MB allocated");
  if (!small || !big) return failures;
  mapping m;
  check(find_mapping(big, &m) == 0, "the 8 MB block is in a mapping of smaps");
  const uintptr_t head = (brk0 + page + huge - 1) & ~(huge - 1);
  check(m.start == head, "the advised region starts at the first 2 MB boundary a page above the old break");
  check(m.end <= brk1 && m.end - m.start >= (28u << 20) && m.end % huge == 0,
        "it ends on a 2 MB boundary below the break, 28 MB or more above its start");
  check(m.advised, "its VmFlags carry hg (MADV_HUGEPAGE)");
  check((uintptr_t)small >= brk0 && (uintptr_t)small + (1u << 20) <= brk1,
        "the 1 MB block is in the heap the call grew, not a map");
  check((uintptr_t)big >= m.start && (uintptr_t)big + (8u << 20) <= m.end, "the 8 MB block is in the advised region");
  /* freed and asked again: from the heap, not mapped anew */
  free(big);
  char *const again = malloc(8 << 20);
  check((uintptr_t)again >= m.start && (uintptr_t)again + (8u << 20) <= m.end, "8 MB freed and asked again: the heap");
  if (!huge_pages_here()) {
    printf("the kernel gives this process no 2 MB pages (mode, page size or prctl): huge pages not checked\n");
    return failures;
  }
  const long fallbacks0 = thp_fallbacks();
  memset(small, 1, 1 << 20);
  memset(again, 1, 8 << 20);
  mapping t;
  find_mapping(again, &t);
  printf("advised region: Rss %ld kB, AnonHugePages %ld kB\n", t.rss_kb, t.huge_kb);
  /* the count is the whole machine's: another process's fallback skips the check too */
  if (thp_fallbacks() != fallbacks0) {
    printf("the kernel fell back to 4 kB pages meanwhile (memory fragmented): huge pages not checked\n");
    return failures;
  }
  check(t.huge_kb >= 8 << 10, "the 8 MB touched are in huge pages");
  check(t.rss_kb == t.huge_kb, "every touched page of the region is a huge one (none touched before the advice)");
  free(small);
  free(again);
  return failures;
}

/* A page mapped 4 MB above the break's next 2 MB boundary: the break cannot grow by the 32 MB,
 * glibc maps the block instead, and the call must decline without advising anything (the range
 * from lo to the end of a mapped block would cover other mappings). */
static int blocked_heap(void) {
  const uintptr_t page = (uintptr_t)sysconf(_SC_PAGESIZE), huge = 2u << 20;
  const uintptr_t at = (((uintptr_t)sbrk(0) + huge - 1) & ~(huge - 1)) + (4u << 20);
  void *const wall = mmap((void *)at, page, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED_NOREPLACE, -1, 0);
  if (wall == MAP_FAILED || (uintptr_t)wall != at) {
    printf("no page could be mapped above the break here: not checked\n");
    return failures;
  }
  const int before = advised_mappings();
  const int taken = sc_cli_heap_prefer_huge_pages();
  check(taken == 0, "with a mapping 4 MB above the break the call declines");
  check(advised_mappings() == before, "and no mapping carries the advice");
  char *const p = malloc(8 << 20);
  check(p != NULL, "8 MB are still to be had");
  free(p);
  munmap(wall, page);
  return failures;
}

/* Under an address-space limit 24 MB above what the process maps now: the 32 MB do not fit,
 * the call declines, and 16 MB in 64 kB blocks (each below glibc's default map threshold, so from
 * the heap) are still there to be had. */
static int limited_heap(void) {
  FILE *f = fopen("/proc/self/statm", "r");
  long pages = 0;
  if (!f || fscanf(f, "%ld", &pages) != 1) return 1;
  fclose(f);
  const rlim_t limit = (rlim_t)pages * (rlim_t)sysconf(_SC_PAGESIZE) + (24u << 20);
  const struct rlimit rl = {limit, limit};
  if (setrlimit(RLIMIT_AS, &rl)) {
    printf("the address-space limit cannot be set here: not checked\n");
    return failures;
  }
  const int taken = sc_cli_heap_prefer_huge_pages();
  check(taken == 0, "under the limit the call declines");
  int got = 0;
  enum { PIECE = 64 << 10, PIECES = 256 };
  static void *piece[PIECES];
  for (int k = 0; k < PIECES; k++) {
    piece[k] = malloc(PIECE);
    if (!piece[k]) break;
    memset(piece[k], 1, PIECE);
    got++;
  }
  printf("under the limit: %d of %d blocks of 64 kB\n", got, PIECES);
  check(got == PIECES, "16 MB in 64 kB blocks under a limit 24 MB above the process");
  for (int k = 0; k < got; k++) free(piece[k]);
  return failures;
}

static int advised_fresh(void) { return advised_heap(0); }
static int advised_used(void) { return advised_heap(1); }

static int in_child(int (*body)(void), const char *name) {
  fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) return 1;
  if (pid == 0) {
    const int r = body();
    fflush(stdout);
    _exit(r ? 1 : 0);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status)) {
    printf("FAIL: %s\n", name);
    return 1;
  }
  return 0;
}

int main(void) {
  if (SANITIZED) {
    printf("test_heap: the sanitizers' allocator replaces glibc's here: skipped\n");
    return 77;
  }
  struct rlimit as;
  if (getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY) {
    printf("test_heap: under an address-space limit of its caller's: skipped\n");
    return 77;
  }
  int bad = in_child(advised_fresh, "the advised heap, unused before");
  bad += in_child(advised_used, "the advised heap, used before");
  bad += in_child(limited_heap, "the heap under an address-space limit");
  bad += in_child(blocked_heap, "the heap with a mapping above the break");
  printf("test_heap: %s\n", bad ? "FAILED" : "passed");
  return bad ? 1 : 0;
}
