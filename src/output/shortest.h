/* Floating-point numbers as text in the output tables: the shortest decimal
 * text that strtod reads back to the same double (an exact round trip, as
 * %.17g is, but 0.1 is written "0.1", not "0.10000000000000001"). */
#ifndef SC_SHORTEST_H
#define SC_SHORTEST_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Room sc_format_shortest needs, the NUL included: the longest text is 24
 * characters ("-2.2250738585072014e-308"). */
#define SC_SHORTEST_MAX 32

/* Writes x at buf (SC_SHORTEST_MAX bytes of room) as the fewest significant
 * digits that read back to x, laid out as printf's %g would lay those digits
 * out ("0.001", "1e-05", "2400", "1.7976931348623157e+308", "-0"), NUL-
 * terminated; returns the length. Non-finite values as %.17g writes them
 * ("inf", "-inf", "nan", "-nan"). */
size_t sc_format_shortest(double x, char *buf);

#ifdef __cplusplus
}
#endif

#endif
