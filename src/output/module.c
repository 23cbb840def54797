/* The module loader (module.h). */
#include "module.h"

#include <dlfcn.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "config/config.h"

#ifndef SC_MODULE_BUILD_DIR
#define SC_MODULE_BUILD_DIR ""
#endif

/* The directory of the running executable into dir; 0, or -1. */
static int exe_dir(char *dir, size_t len) {
  const ssize_t n = readlink("/proc/self/exe", dir, len - 1);
  if (n <= 0) return -1;
  dir[n] = 0;
  char *slash = strrchr(dir, '/');
  if (!slash) return -1;
  *slash = 0;
  return 0;
}

const void *sc_module_load(const char *name, const char *what, size_t size, void **handle, char *err, size_t errlen) {
  char file[128], symbol[128], exe[PATH_MAX], up[PATH_MAX + 32];
  snprintf(file, sizeof file, "segcrush_%s.so", name);
  snprintf(symbol, sizeof symbol, "sc_module_%s", name);
  const int have_exe = exe_dir(exe, sizeof exe) == 0;
  snprintf(up, sizeof up, "%s/../lib/segcrush", have_exe ? exe : "");
  const char *env = getenv("SEGCRUSH_MODULE_DIR");
  const int only_env = env && *env; /* then there alone */
  const char *dirs[] = {only_env ? env : NULL, have_exe && !only_env ? exe : NULL, have_exe && !only_env ? up : NULL,
                        SC_MODULE_BUILD_DIR[0] && !only_env ? SC_MODULE_BUILD_DIR : NULL};
  char tried[2048] = "", reason[PATH_MAX + 256] = "not found";
  for (size_t k = 0; k < sizeof dirs / sizeof dirs[0]; k++) {
    if (!dirs[k]) continue;
    char path[PATH_MAX + 160];
    snprintf(path, sizeof path, "%s/%s", dirs[k], file);
    const size_t used = strlen(tried);
    snprintf(tried + used, sizeof tried - used, "%s%s", used ? ", " : "", dirs[k]);
    if (access(path, F_OK) != 0) continue;
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      const char *e = dlerror();
      snprintf(reason, sizeof reason, "%s", e ? e : "dlopen failed");
      continue;
    }
    const sc_module_header *head = dlsym(h, symbol);
    if (!head || head->abi != SC_MODULE_ABI || head->size != size || head->config_size != sizeof(sc_config)) {
      snprintf(reason, sizeof reason, "%s is %s", path,
               head ? "from another build of segcrush (rebuild both)" : "not a segcrush module");
      continue; /* left loaded: a module is never closed */
    }
    if (handle) *handle = h;
    return head;
  }
  snprintf(err, errlen,
           "%s needs the module %s, which cannot be loaded (%s; looked in: %s); it is built beside the segcrush "
           "executable (set SEGCRUSH_MODULE_DIR to the directory that holds it)",
           what, file, reason, tried[0] ? tried : "nowhere");
  return NULL;
}

void *sc_module_symbol(void *handle, const char *symbol) { return dlsym(handle, symbol); }
