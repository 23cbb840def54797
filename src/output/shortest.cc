// sc_format_shortest (shortest.h) through the C++ standard library's
// std::to_chars, which finds the shortest digits that round-trip (GCC's
// libstdc++ implements it with Ryu). chars_format::general lays them out as
// %g does. The only C++ file of segcrush: no exceptions, no RTTI, and linked
// with libstdc++ statically, so that a run does not load libstdc++.so for it
// (docs/performance.md, "Start-up and number writing").
#include "shortest.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

extern "C" size_t sc_format_shortest(double x, char *buf) {
  if (!std::isfinite(x)) return (size_t)std::snprintf(buf, SC_SHORTEST_MAX, "%.17g", x);
  const std::to_chars_result r = std::to_chars(buf, buf + SC_SHORTEST_MAX - 1, x, std::chars_format::general);
  if (r.ec != std::errc()) return (size_t)std::snprintf(buf, SC_SHORTEST_MAX, "%.17g", x); // no room: cannot happen
  *r.ptr = 0;
  return (size_t)(r.ptr - buf);
}
