/* The table of segcrush_expr.so (output/module.h): muparser, which parses
 * and evaluates the expressions a scene may give for its laws. muparser is a
 * C++ library (it brings libstdc++ and libmuparser), so it loads with the
 * first scene that has an expression; a scene without one loads neither. */
#ifndef SC_EXPR_MODULE_H
#define SC_EXPR_MODULE_H

#include "output/module.h"

/* What went wrong in a compile: muparser's error code (or SC_EXPR_LIST,
 * SC_EXPR_ASSIGN, SC_EXPR_NOMEM), the 0-based character of the text where
 * it did, and the token there. */
enum { SC_EXPR_LIST = -2, SC_EXPR_ASSIGN = -3, SC_EXPR_NOMEM = -4 };
typedef struct sc_expr_fault {
  int code, pos;
  char token[64];
} sc_expr_fault;

typedef struct sc_expr_module {
  sc_module_header header;
  /* A parser for text in the variables names[k], bound to slots[k] (read at
   * every evaluation), and the named constants; parsed here, once. NULL with
   * *fault set when the text is not one expression in these names. */
  void *(*compile)(const char *text, int nvars, const char *const *names, double *slots, int nconst,
                   const char *const *cnames, const double *cvalues, sc_expr_fault *fault);
  double (*eval)(void *parser);
  void (*release)(void *parser);
} sc_expr_module;

#endif
