/* sc_format_shortest (src/output/shortest.h): the text reads back to the
 * very double, no text with fewer significant digits does, among the texts
 * with as few digits it is the nearest one, and its layout is %g's (fixed
 * for 1e-4 <= |x| < 1e6). Checked on hard cases written out by hand and on
 * random doubles, against an oracle of C's own strtod and snprintf
 * (t_k_digits_round_trip in support.c says why it is one). */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output/shortest.h"
#include "support.h"

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* A decimal as sign, digit string without leading or trailing zeros and the
 * exponent of its first digit (x = 0.d1d2... * 10^(e+1)). */
typedef struct decimal {
  int neg, ndigits, exp;
  char digits[40];
} decimal;

/* Reads the text of a finite number ("-0.00123", "1.5e+06", "2400") into d. */
static int parse_decimal(const char *s, decimal *d) {
  memset(d, 0, sizeof *d);
  if (*s == '-') d->neg = 1, s++;
  int point = -1, n = 0, lead = 1, pos = 0; /* pos: digits seen before the point (as written) */
  int first = 0;                            /* position of the first nonzero digit, counted as pos */
  for (; (*s >= '0' && *s <= '9') || *s == '.'; s++) {
    if (*s == '.') {
      point = pos;
      continue;
    }
    if (lead && *s == '0') {
      pos++;
      continue;
    }
    if (lead) first = pos, lead = 0;
    if (n < 39) d->digits[n++] = *s;
    pos++;
  }
  if (point < 0) point = pos;
  int e10 = 0;
  if (*s == 'e') e10 = atoi(s + 1);
  while (n > 0 && d->digits[n - 1] == '0') n--;
  d->digits[n] = 0;
  d->ndigits = n;
  d->exp = n ? point - first - 1 + e10 : 0;
  return 0;
}

static long checked = 0;

/* Every property of the text of one finite x; quiet unless something fails. */
static void check_value(double x) {
  char text[SC_SHORTEST_MAX + 8];
  memset(text, 'X', sizeof text);
  const size_t len = sc_format_shortest(x, text);
  checked++;
  EXPECT(len == strlen(text) && len < SC_SHORTEST_MAX, "%.17g: length %zu of '%s'", x, len, text);
  char *end;
  const double back = strtod(text, &end);
  EXPECT(*end == 0 && same_bits(back, x), "%.17g: '%s' reads back as %.17g", x, text, back);
  decimal d;
  parse_decimal(text, &d);
  EXPECT(d.neg == (signbit(x) != 0), "%.17g: sign of '%s'", x, text);
  if (x == 0) {
    EXPECT(!strcmp(text, signbit(x) ? "-0" : "0"), "zero written '%s'", text);
    return;
  }
  const int k = d.ndigits;
  EXPECT(k >= 1 && k <= 17, "%.17g: '%s' has %d digits", x, text, k);
  EXPECT(!t_k_digits_round_trip(x, k - 1), "%.17g: '%s' has %d digits, but %d suffice", x, text, k, k - 1);
  EXPECT(t_shortest_of(text, len, x), "%.17g: '%s' is not the shortest round-trip text", x, text);
  /* the nearest of the k-digit texts: printf's correctly rounded one when that reads back */
  char rn[64];
  snprintf(rn, sizeof rn, "%.*e", k - 1, x);
  if (same_bits(strtod(rn, NULL), x)) {
    decimal r;
    parse_decimal(rn, &r);
    EXPECT(r.exp == d.exp && !strcmp(r.digits, d.digits), "%.17g: '%s' is not the nearest %d-digit text '%s'", x, text,
           k, rn);
  }
  /* %g's layout: fixed when -4 <= exponent < 6, else one digit, a point if more follow, e, sign, two digits at least */
  const int fixed = d.exp >= -4 && d.exp < 6;
  EXPECT(fixed == (strchr(text, 'e') == NULL), "%.17g: '%s' (exponent %d) in the wrong layout", x, text, d.exp);
  if (!fixed) {
    char want[64];
    const char *e = strchr(text, 'e');
    snprintf(want, sizeof want, "%se%c%02d", d.neg ? "-" : "", d.exp < 0 ? '-' : '+', abs(d.exp));
    EXPECT(e && !strcmp(e, strchr(want, 'e')), "%.17g: exponent of '%s'", x, text);
  }
}

/* A hard case with the text it must be. */
static void check_text(double x, const char *want) {
  char text[SC_SHORTEST_MAX];
  sc_format_shortest(x, text);
  EXPECT(!strcmp(text, want), "%.17g written '%s', not '%s'", x, text, want);
  if (isfinite(x)) check_value(x);
}

/* splitmix64: a reproducible stream of 64-bit patterns */
static uint64_t next(uint64_t *s) {
  uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

int main(void) {
  /* the oracle itself: 0.1 needs 1 digit, 0.1 + 0.2 needs 17 */
  EXPECT(t_k_digits_round_trip(0.1, 1) && !t_k_digits_round_trip(0.1 + 0.2, 16) && t_k_digits_round_trip(0.1 + 0.2, 17),
         "the independent oracle is wrong");
  /* values where %.15g, %.16g and %.17g differ, and what %.17g wrote before */
  check_text(0.1, "0.1");                          /* %.17g: 0.10000000000000001 */
  check_text(0.3, "0.3");                          /* %.17g: 0.29999999999999999 */
  check_text(0.1 + 0.2, "0.30000000000000004");    /* %.16g 0.3 does not read back */
  check_text(1.0 / 3, "0.3333333333333333");       /* 16 digits */
  check_text(2.0 / 3, "0.6666666666666666");
  check_text(2.4, "2.4");                          /* %.17g: 2.3999999999999999 */
  check_text(0.03, "0.03");                        /* %.17g: 0.029999999999999999 */
  check_text(1.7250000000000001, "1.725");
  check_text(1e23, "1e+23");                       /* %.17g: 9.9999999999999992e+22 */
  check_text(9007199254740993.0, "9.007199254740992e+15"); /* rounds to 2^53 */
  /* subnormals and the ends of the range */
  check_text(5e-324, "5e-324");                    /* the least subnormal, 2^-1074 */
  check_text(-5e-324, "-5e-324");
  check_text(1e-310, "1e-310");
  check_text(2.225073858507201e-308, "2.225073858507201e-308"); /* the largest subnormal */
  check_text(DBL_MIN, "2.2250738585072014e-308");
  check_text(DBL_MAX, "1.7976931348623157e+308");
  check_text(-DBL_MAX, "-1.7976931348623157e+308");
  /* powers of two (their round-trip interval is lopsided) */
  check_text(0.5, "0.5");
  check_text(1024, "1024");
  check_text(1048576, "1.048576e+06");
  check_text(9223372036854775808.0, "9.223372036854776e+18"); /* 2^63 */
  check_text(ldexp(1, -20), "9.5367431640625e-07");
  /* zeros, integers, the layout's edges */
  check_text(0.0, "0");
  check_text(-0.0, "-0");
  check_text(1, "1");
  check_text(-2, "-2");
  check_text(2400, "2400");
  check_text(100, "100");
  check_text(123456, "123456");
  check_text(999999, "999999");
  check_text(1e6, "1e+06");
  check_text(1e-4, "0.0001");
  check_text(1.2345e-4, "0.00012345");
  check_text(1e-5, "1e-05");
  check_text(1e100, "1e+100");
  /* not finite: as %.17g writes them */
  check_text(INFINITY, "inf");
  check_text(-INFINITY, "-inf");
  check_text(NAN, "nan");
  check_text(-NAN, "-nan");
  /* powers of two and of ten over the whole range, and their neighbours */
  for (int e = -1074; e <= 1023; e++) {
    const double p = ldexp(1, e);
    check_value(p);
    check_value(nextafter(p, 0));
    check_value(nextafter(p, INFINITY));
  }
  for (int e = -323; e <= 308; e++) {
    char s[16];
    snprintf(s, sizeof s, "1e%d", e);
    const double p = strtod(s, NULL);
    check_value(p);
    check_value(nextafter(p, 0));
    check_value(-nextafter(p, INFINITY));
  }
  /* random doubles: any bit pattern (all exponents, subnormals), and fractions in [0, 1] as in the tables */
  uint64_t seed = 14;
  for (int i = 0; i < 200000; i++) {
    const uint64_t bits = next(&seed);
    double x;
    memcpy(&x, &bits, sizeof x);
    if (isfinite(x)) check_value(x);
    check_value((double)(next(&seed) >> 11) * 0x1p-53);
  }
  printf("test_shortest: %ld values checked\n", checked);
  return t_finish("shortest");
}
