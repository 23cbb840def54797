/* The command line's heap: one region of the address space that the kernel
 * may back with 2 MB pages (transparent huge pages), so that a run's first
 * touches of its matrices and vectors cost a fault per 2 MB instead of one
 * per 4 kB page. A policy of the process, so the program's, not the
 * library's: a program embedding libsegcrush keeps its own heap
 * (docs/performance.md, "The command line's heap in huge pages"). */
#ifndef SC_CLI_HEAP_H
#define SC_CLI_HEAP_H

/* Asks glibc to serve every allocation below 32 MB from its heap and never
 * to trim it, grows the heap by 32 MB and advises the kernel that those
 * 32 MB may use huge pages. Call first thing in main. Returns 1 if the
 * advice was taken, 0 if not (another allocator, no brk heap, no room for
 * the 32 MB under an address-space limit, a kernel without transparent
 * huge pages): the heap then has 4 kB pages, as it would have had. */
int sc_cli_heap_prefer_huge_pages(void);

#endif
