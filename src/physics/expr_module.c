/* segcrush_expr.so (expr_module.h): the only file that calls muparser.
 * Nothing a scene writes can run code: muparser knows numbers, the
 * variables and constants defined here, its arithmetic, comparison and
 * conditional operators and its built-in functions (sin, exp, sqrt, min, ...),
 * and nothing that reaches files, the environment or memory. */
#include <muParserDLL.h>
#include <stdio.h>
#include <string.h>

#include "config/config.h"
#include "physics/expr_module.h"

static void set_fault(sc_expr_fault *f, int code, int pos, const char *token) {
  f->code = code;
  f->pos = pos;
  snprintf(f->token, sizeof f->token, "%s", token ? token : "");
}

/* a lone '=' (not part of <=, >=, ==, !=) assigns to a variable in muparser */
static int assignment_at(const char *text) {
  for (const char *p = text; *p; p++)
    if (*p == '=' && (p == text || !strchr("<>=!", p[-1])) && p[1] != '=') return (int)(p - text);
  return -1;
}

static void *compile(const char *text, int nvars, const char *const *names, double *slots, int nconst,
                     const char *const *cnames, const double *cvalues, sc_expr_fault *fault) {
  const int at = assignment_at(text);
  if (at >= 0) {
    set_fault(fault, SC_EXPR_ASSIGN, at, "=");
    return NULL;
  }
  muParserHandle_t h = mupCreate(muBASETYPE_FLOAT);
  if (!h) {
    set_fault(fault, SC_EXPR_NOMEM, -1, NULL);
    return NULL;
  }
  for (int k = 0; k < nvars; k++) mupDefineVar(h, names[k], &slots[k]);
  for (int k = 0; k < nconst; k++) mupDefineConst(h, cnames[k], cvalues[k]);
  if (mupError(h)) { /* a name muparser refuses (the callers check names first) */
    set_fault(fault, mupGetErrorCode(h), -1, mupGetErrorToken(h));
    mupRelease(h);
    return NULL;
  }
  mupSetExpr(h, text);
  int nresults = 0;
  mupEvalMulti(h, &nresults); /* parses now, so that errors show at load */
  if (mupError(h)) {
    set_fault(fault, mupGetErrorCode(h), mupGetErrorPos(h), mupGetErrorToken(h));
    mupRelease(h);
    return NULL;
  }
  if (nresults != 1) {
    const char *comma = strchr(text, ',');
    set_fault(fault, SC_EXPR_LIST, comma ? (int)(comma - text) : -1, ",");
    mupRelease(h);
    return NULL;
  }
  return h;
}

static double eval(void *parser) { return mupEval(parser); }
static void release(void *parser) { mupRelease(parser); }

/* the module's one exported symbol (output/module.h) */
__attribute__((visibility("default"))) const sc_expr_module sc_module_expr = {SC_MODULE_HEADER(sc_expr_module), compile,
                                                                              eval, release};
