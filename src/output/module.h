/* Loadable modules: the parts of segcrush that need a large library are
 * built apart from it, as segcrush_netcdf.so (run.nc, checkpoint.nc: NetCDF,
 * which brings HDF5, curl, GnuTLS, Kerberos, LDAP, ICU) and segcrush_plot.so
 * (the pictures: PLplot, cairo), and loaded with dlopen by the first call
 * that needs them, so that a run which writes neither run.nc nor pictures
 * loads none of those libraries (docs/performance.md, "Start-up and number
 * writing"). A module exports one table of function pointers, named
 * sc_module_<name>, that starts with an sc_module_header. Modules stay
 * loaded until the process exits (HDF5 and PLplot keep state of their own),
 * so nothing here is ever closed, and nothing is cached on this side: a
 * second dlopen of a loaded module only finds it in the loader's list. */
#ifndef SC_MODULE_H
#define SC_MODULE_H

#include <stddef.h>

/* Changes whenever a table changes; the header below also guards sizes. */
#define SC_MODULE_ABI 1

typedef struct sc_module_header {
  unsigned abi;       /* SC_MODULE_ABI of the module's build */
  size_t size;        /* sizeof its table */
  size_t config_size; /* sizeof (sc_config) of its build */
} sc_module_header;

/* The header a module's table starts with. */
#define SC_MODULE_HEADER(table_type) {SC_MODULE_ABI, sizeof(table_type), sizeof(sc_config)}

/* Loads segcrush_<name>.so from $SEGCRUSH_MODULE_DIR when that is set, else
 * from the first of these directories that holds it: the directory of the
 * running executable, its ../lib/segcrush, and the build tree it was built
 * in. Returns its table
 * sc_module_<name> (of size bytes) and sets *handle (may be NULL: not
 * wanted); NULL with err naming the module, what it is for (what), the
 * directories tried and the loader's reason. */
const void *sc_module_load(const char *name, const char *what, size_t size, void **handle, char *err, size_t errlen);

/* A symbol of a loaded module or of the libraries it depends on; NULL if none. */
void *sc_module_symbol(void *handle, const char *symbol);

#endif
