/* EXPECT for the tests that see only the public header segcrush.h
 * (support.h's needs the internal ones): each includes this once and
 * reports expect_failures at the end. */
#ifndef SC_PUBLIC_EXPECT_H
#define SC_PUBLIC_EXPECT_H

#include <stdio.h>

static int expect_failures;
#define EXPECT(cond, ...)                                             \
  do {                                                                \
    if (!(cond)) {                                                    \
      expect_failures++;                                              \
      fprintf(stderr, "FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond); \
      fprintf(stderr, __VA_ARGS__);                                   \
      fputc('\n', stderr);                                            \
    }                                                                 \
  } while (0)

#endif
