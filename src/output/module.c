/* The module loader (module.h). */
#define _GNU_SOURCE /* dladdr */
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
/* where an installed executable's modules are, from its directory */
#ifndef SC_MODULE_FROM_BINDIR
#define SC_MODULE_FROM_BINDIR "../lib/segcrush"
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

/* The directory of the shared library this code is in (libsegcrush.so,
 * loaded by a program such as python) into dir; 0, or -1 when the code is
 * in the executable itself. */
static int library_dir(char *dir, size_t len) {
  Dl_info info;
  char real[PATH_MAX], self[PATH_MAX];
  if (!dladdr((const void *)sc_module_load, &info) || !info.dli_fname || !realpath(info.dli_fname, real)) return -1;
  if (realpath("/proc/self/exe", self) && !strcmp(real, self)) return -1; /* the executable */
  char *slash = strrchr(real, '/');
  if (!slash) return -1;
  *slash = 0;
  snprintf(dir, len, "%s", real);
  return 0;
}

const void *sc_module_load(const char *name, const char *what, size_t size, void **handle, char *err, size_t errlen) {
  char file[128], symbol[128], exe[PATH_MAX], up[PATH_MAX + 32], lib[PATH_MAX], libsub[PATH_MAX + 16];
  snprintf(file, sizeof file, "segcrush_%s.so", name);
  snprintf(symbol, sizeof symbol, "sc_module_%s", name);
  const int have_exe = exe_dir(exe, sizeof exe) == 0;
  snprintf(up, sizeof up, "%s/" SC_MODULE_FROM_BINDIR, have_exe ? exe : "");
  /* a program that loaded libsegcrush.so: the modules beside it (the build
   * tree) or in its segcrush/ (installed), before the program's own place */
  const int have_lib = library_dir(lib, sizeof lib) == 0;
  snprintf(libsub, sizeof libsub, "%s/segcrush", have_lib ? lib : "");
  const char *env = getenv("SEGCRUSH_MODULE_DIR");
  const int only_env = env && *env; /* then there alone */
  const char *dirs[] = {only_env ? env : NULL,
                        have_lib && !only_env ? lib : NULL,
                        have_lib && !only_env ? libsub : NULL,
                        have_exe && !only_env ? exe : NULL,
                        have_exe && !only_env ? up : NULL,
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
