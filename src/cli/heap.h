/* The command line's heap: one region of the address space that the kernel
 * may back with 2 MB pages (transparent huge pages), so that a run's first
 * touches of its matrices and vectors cost a fault per 2 MB instead of one
 * per 4 kB page. A policy of the process, so the program's, not the
 * library's: a program embedding libsegcrush keeps its own heap
 * (docs/performance.md, "The command line's heap in huge pages"). */
#ifndef SC_CLI_HEAP_H
#define SC_CLI_HEAP_H

/* Asks glibc to serve every allocation below 32 MB from its heap and never
 * to trim it, grows the heap by 32 MB and advises the kernel that 30 MB of
 * it may use huge pages. Call first thing in main. Returns 1 if the kernel
 * took the advice (it may still give 4 kB pages: THP in `never` mode, or
 * disabled for the process); 0 if not: another allocator, no brk heap, a
 * break that cannot grow by the 32 MB (an address-space limit, a mapping
 * above it), a kernel without THP. After a 0 the heap has 4 kB pages; the
 * two thresholds may be set and the break moved by up to 2 MB. */
int sc_cli_heap_prefer_huge_pages(void);

#endif
