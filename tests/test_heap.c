/* The command line's heap (src/cli/heap.c): what it changes is what the
 * kernel and glibc report, so this reads /proc/self/smaps, the break and
 * where blocks land, in processes of its own (the call must come before
 * anything else allocates much, and it changes the whole process).
 *   - the advised region starts on a 2 MB boundary just above the heap's
 *     first page and holds most of the 32 MB the heap grew by; blocks of 1
 *     and 8 MB come from it, not from maps of their own;
 *   - where the kernel gives huge pages to advised memory, every page of
 *     that region a program touched is a huge one (one touched before the
 *     advice would keep its 2 MB range in 4 kB pages);
 *   - under an address-space limit with no room for the 32 MB the call
 *     declines, and a program that fits under the limit still gets its
 *     memory. */
#define _DEFAULT_SOURCE /* sbrk */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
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

/* The kernel's transparent huge page mode is madvise or always. */
static int thp_for_advised(void) {
  FILE *f = fopen("/sys/kernel/mm/transparent_hugepage/enabled", "r");
  char s[128] = "";
  if (f) {
    if (!fgets(s, sizeof s, f)) s[0] = 0;
    fclose(f);
  }
  return strstr(s, "[madvise]") || strstr(s, "[always]");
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
  char *const brk0 = sbrk(0);
  const int taken = sc_cli_heap_prefer_huge_pages();
  char *const brk1 = sbrk(0);
  printf("break %p -> %p, advice %s\n", (void *)brk0, (void *)brk1, taken ? "taken" : "declined");
  if (!thp_for_advised()) {
    printf("transparent huge pages off here: only the heap's growth is checked\n");
    check(brk1 - brk0 >= (32 << 20) - 8192, "the heap grew by 32 MB");
    return failures;
  }
  check(taken == 1, "the advice is taken where the kernel has transparent huge pages");
  char *const small = malloc(1 << 20), *const big = malloc(8 << 20);
  check(small && big, "1 and 8 MB allocated");
  if (!small || !big) return failures;
  mapping m;
  check(find_mapping(big, &m) == 0, "the 8 MB block is in a mapping of smaps");
  const uintptr_t head = ((uintptr_t)brk0 + 4096 + (2u << 20) - 1) & ~(uintptr_t)((2u << 20) - 1);
  check(m.start == head, "the advised region starts at the first 2 MB boundary a page above the old break");
  check(m.end <= (uintptr_t)brk1 && m.end - m.start >= (28u << 20) && m.end % (2u << 20) == 0,
        "it ends on a 2 MB boundary below the break, 28 MB or more above its start");
  check(m.advised, "its VmFlags carry hg (MADV_HUGEPAGE)");
  check(small >= brk0 && small + (1 << 20) <= brk1, "the 1 MB block is in the heap the call grew, not a map");
  check((uintptr_t)big >= m.start && (uintptr_t)big + (8 << 20) <= m.end, "the 8 MB block is in the advised region");
  /* freed and asked again: from the heap, not mapped anew */
  free(big);
  char *const again = malloc(8 << 20);
  check((uintptr_t)again >= m.start && (uintptr_t)again + (8 << 20) <= m.end, "8 MB freed and asked again: the heap");
  const long fallbacks0 = thp_fallbacks();
  memset(small, 1, 1 << 20);
  memset(again, 1, 8 << 20);
  mapping t;
  find_mapping(again, &t);
  printf("advised region: Rss %ld kB, AnonHugePages %ld kB\n", t.rss_kb, t.huge_kb);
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
  if (setrlimit(RLIMIT_AS, &rl)) return 1;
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
  int bad = in_child(advised_fresh, "the advised heap, unused before");
  bad += in_child(advised_used, "the advised heap, used before");
  bad += in_child(limited_heap, "the heap under an address-space limit");
  printf("test_heap: %s\n", bad ? "FAILED" : "passed");
  return bad ? 1 : 0;
}
