// The header from C++: its functions have C linkage (extern "C").
#include <cstdio>
#include <cstring>

#include <segcrush/segcrush.h>

int main() {
  std::printf("segcrush %s from C++\n", sc_version());
  return std::strcmp(sc_version(), SC_VERSION) != 0;
}
