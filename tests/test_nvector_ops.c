/* The project's serial vector operations (src/integrate/nvector_ops.c)
 * against the installed SUNDIALS library's own, bit for bit: every special
 * case of the coefficients (1, -1, a == b, a == -b, general, 0) and every
 * aliasing of the output with an input that SUNDIALS' integrators use, on
 * random data with mixed signs and magnitudes. A different case order, a
 * swapped operand or a reassociated sum changes bits here. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "integrate/impl.h"

enum { N = 1001 };

static unsigned long long lcg = 88172645463325252ull;
static double rnd(void) {
  lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
  const double u = (double)(lcg >> 11) / 9007199254740992.0;
  return (u - 0.4) * pow(10.0, (double)(int)(u * 13) - 6);
}

typedef struct {
  N_Vector v[3]; /* x, y, z */
} trio;

static void fill(trio *lib, trio *own) {
  for (int k = 0; k < 3; k++)
    for (int i = 0; i < N; i++) NV_Ith_S(lib->v[k], i) = NV_Ith_S(own->v[k], i) = rnd();
}

static int same(N_Vector a, N_Vector b, const char *what, int *fails) {
  if (memcmp(NV_DATA_S(a), NV_DATA_S(b), N * sizeof(double)) != 0) {
    int i = 0;
    while (NV_Ith_S(a, i) == NV_Ith_S(b, i) && i < N - 1) i++;
    fprintf(stderr, "FAIL %s: element %d library %.17g ours %.17g\n", what, i, NV_Ith_S(a, i), NV_Ith_S(b, i));
    ++*fails;
    return 0;
  }
  return 1;
}

static void same_real(double a, double b, const char *what, int *fails) {
  if (memcmp(&a, &b, sizeof a) != 0) {
    fprintf(stderr, "FAIL %s: library %.17g ours %.17g\n", what, a, b);
    ++*fails;
  }
}

int main(void) {
  SUNContext ctx;
  if (SUNContext_Create(SC_SUN_COMM, &ctx)) return 1;
  trio lib, own;
  N_Vector own_proto = N_VNew_Serial(N, ctx);
  sc_nvector_fast_ops(own_proto);
  for (int k = 0; k < 3; k++) {
    lib.v[k] = N_VNew_Serial(N, ctx);
    own.v[k] = N_VClone(own_proto); /* a clone carries the ops, as SUNDIALS' work vectors do */
  }
  if (own.v[0]->ops->nvlinearsum == lib.v[0]->ops->nvlinearsum) {
    fprintf(stderr, "FAIL: the clone does not carry our operations\n");
    return 1;
  }
  int fails = 0, checks = 0;
  const double coef[] = {1, -1, 0, 2.5, -0.7, 1e-9};
  const int nc = (int)(sizeof coef / sizeof *coef);
  char what[128];
  /* linear sum: all coefficient pairs (including a == b and a == -b), output z, x or y */
  for (int ia = 0; ia < nc; ia++)
    for (int ib = -1; ib < nc; ib++)
      for (int alias = 0; alias < 3; alias++) {
        const double a = coef[ia], b = ib < 0 ? -coef[ia] : coef[ib];
        fill(&lib, &own);
        const int out = alias == 0 ? 2 : alias - 1;
        N_VLinearSum(a, lib.v[0], b, lib.v[1], lib.v[out]);
        N_VLinearSum(a, own.v[0], b, own.v[1], own.v[out]);
        snprintf(what, sizeof what, "linear sum a=%g b=%g into %c", a, b, "zxy"[alias]);
        same(lib.v[out], own.v[out], what, &fails);
        checks++;
      }
  for (int ic = 0; ic < nc; ic++)
    for (int alias = 0; alias < 2; alias++) {
      fill(&lib, &own);
      const int out = alias ? 0 : 2;
      N_VScale(coef[ic], lib.v[0], lib.v[out]);
      N_VScale(coef[ic], own.v[0], own.v[out]);
      snprintf(what, sizeof what, "scale c=%g%s", coef[ic], alias ? " in place" : "");
      same(lib.v[out], own.v[out], what, &fails);
      N_VAddConst(lib.v[0], coef[ic], lib.v[out]);
      N_VAddConst(own.v[0], coef[ic], own.v[out]);
      snprintf(what, sizeof what, "add const %g", coef[ic]);
      same(lib.v[out], own.v[out], what, &fails);
      N_VConst(coef[ic], lib.v[2]);
      N_VConst(coef[ic], own.v[2]);
      same(lib.v[2], own.v[2], "const", &fails);
      checks += 3;
    }
  fill(&lib, &own);
  N_VProd(lib.v[0], lib.v[1], lib.v[2]);
  N_VProd(own.v[0], own.v[1], own.v[2]);
  same(lib.v[2], own.v[2], "prod", &fails);
  N_VAbs(lib.v[0], lib.v[2]);
  N_VAbs(own.v[0], own.v[2]);
  same(lib.v[2], own.v[2], "abs", &fails);
  N_VInv(lib.v[1], lib.v[2]);
  N_VInv(own.v[1], own.v[2]);
  same(lib.v[2], own.v[2], "inv", &fails);
  same_real(N_VWrmsNorm(lib.v[0], lib.v[1]), N_VWrmsNorm(own.v[0], own.v[1]), "wrms norm", &fails);
  same_real(N_VWSqrSumLocal(lib.v[0], lib.v[1]), N_VWSqrSumLocal(own.v[0], own.v[1]), "weighted square sum", &fails);
  checks += 5;
  /* The linear combination: the library's vectors have no fused operation,
   * so SUNDIALS builds it from scale and linear sum (a pass a term); ours
   * is one operation of up to five terms a pass. 1 to 18 terms (ARK5(4)8's
   * solution takes 2 x 8 + 1), every coefficient of coef in every position
   * (the first one included), a random one every fourth term, data with
   * +0 and -0 among them (a term of coefficient 0 still adds -0 + 0 = +0),
   * the output a separate vector, the first term, a middle or the last
   * term (a partial sum there). */
  enum { NV = 19 };
  N_Vector lv[NV], ov[NV];
  for (int k = 0; k < NV; k++) lv[k] = N_VNew_Serial(N, ctx), ov[k] = N_VClone(own_proto);
  if (!ov[0]->ops->nvlinearcombination || lv[0]->ops->nvlinearcombination) {
    fprintf(stderr, "FAIL: the linear combination is not ours alone\n");
    return 1;
  }
  static const char *const into[] = {"a separate vector", "the first term", "a middle term", "the last term"};
  for (int nvec = 1; nvec < NV; nvec++)
    for (int shift = 0; shift < nc; shift++)
      for (int alias = 0; alias < 4; alias++) {
        if (alias >= 2 && nvec < 2) continue;
        for (int k = 0; k < NV; k++)
          for (int i = 0; i < N; i++)
            NV_Ith_S(lv[k], i) = NV_Ith_S(ov[k], i) = i % 17 == k ? 0.0 : i % 19 == k ? -0.0 : rnd();
        double c[NV];
        for (int k = 0; k < nvec; k++) c[k] = k % 4 == 3 ? rnd() : coef[(k + shift) % nc];
        const int out = alias == 0 ? NV - 1 : alias == 1 ? 0 : alias == 2 ? nvec / 2 : nvec - 1;
        N_VLinearCombination(nvec, c, lv, lv[out]);
        N_VLinearCombination(nvec, c, ov, ov[out]);
        snprintf(what, sizeof what, "linear combination of %d (first coefficient %g) into %s", nvec, c[0],
                 into[alias]);
        same(lv[out], ov[out], what, &fails);
        checks++;
      }
  for (int k = 0; k < NV; k++) N_VDestroy(lv[k]), N_VDestroy(ov[k]);
  printf("%d checks, %d failed\n", checks, fails);
  for (int k = 0; k < 3; k++) N_VDestroy(lib.v[k]), N_VDestroy(own.v[k]);
  N_VDestroy(own_proto);
  SUNContext_Free(&ctx);
  return fails != 0;
}
