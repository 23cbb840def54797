/* The table of segcrush_mpi.so (output/module.h): MPI (OpenMPI and what it
 * brings: hwloc, libevent, udev) is loaded only by `segcrush sweep` started
 * under mpirun. sweep_mpi.c is the module; the dealer calls back into the
 * core for the members' runs and the progress line. */
#ifndef SC_MPI_MODULE_H
#define SC_MPI_MODULE_H

#include "config/config.h"
#include "output/module.h"
#include "sweep/sweep.h"

typedef struct sc_mpi_module {
  sc_module_header header;
  /* MPI_Init, and this rank and the number of ranks; 0, or -1 */
  int (*init)(int *argc, char ***argv, int *rank, int *size);
  /* the largest of every rank's value (every rank calls it) */
  int (*allreduce_max)(int value);
  void (*finalize)(void);
  /* rank 0 deals the indices todo[0..ntodo) to ranks 1.. as they ask and
   * writes each member's exit status into status[]; the other ranks run
   * what they are dealt (through the core's run_member; show: the progress
   * line). 0, or -1 on an MPI failure. */
  int (*deal)(const sc_sweep *sweep, const size_t *todo, size_t ntodo, int *status, int rank, int size,
              sc_sweep_progress *progress, int (*run_member)(const sc_sweep *, size_t, const volatile sig_atomic_t *),
              void (*show)(sc_sweep_progress *, int));
} sc_mpi_module;

#endif
