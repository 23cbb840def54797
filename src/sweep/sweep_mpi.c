/* segcrush_mpi.so (mpi_module.h), the MPI dealer (style.md: the
 * manager-worker loop): rank 0 hands out member indices as workers ask
 * (MPI_Recv from MPI_ANY_SOURCE), so long members do not hold up the rest;
 * a worker sends back only the index and its exit status. Every rank has
 * loaded and validated the same sweep and writes its own members'
 * directories on the shared file system; rank 0 reads them back for
 * sweep.csv, exactly as with -j 1. The only file that calls MPI. */
#include <mpi.h>

#include "sweep/mpi_module.h"

enum { TAG_WORK = 1, TAG_DONE = 2 };

static int deal(const sc_sweep *sw, const size_t *todo, size_t ntodo, int *status, int rank, int size,
                sc_sweep_progress *p, int (*run_member)(const sc_sweep *, size_t, const volatile sig_atomic_t *),
                void (*show)(sc_sweep_progress *, int)) {
  if (rank == 0) {
    size_t next = 0;
    long msg[2];
    /* the first index for every worker, or stop */
    for (int r = 1; r < size; r++) {
      msg[0] = next < ntodo ? (long)todo[next++] : -1;
      if (msg[0] >= 0) p->running++;
      if (MPI_Send(msg, 1, MPI_LONG, r, TAG_WORK, MPI_COMM_WORLD) != MPI_SUCCESS) return -1;
    }
    show(p, 0);
    while (p->running) {
      MPI_Status ms;
      if (MPI_Recv(msg, 2, MPI_LONG, MPI_ANY_SOURCE, TAG_DONE, MPI_COMM_WORLD, &ms) != MPI_SUCCESS) return -1;
      p->running--;
      status[msg[0]] = (int)msg[1];
      p->done++;
      if (msg[1]) p->failed++;
      long work = next < ntodo ? (long)todo[next++] : -1;
      if (work >= 0) p->running++;
      if (MPI_Send(&work, 1, MPI_LONG, ms.MPI_SOURCE, TAG_WORK, MPI_COMM_WORLD) != MPI_SUCCESS) return -1;
      show(p, 0);
    }
    return 0;
  }
  for (;;) {
    long i, msg[2];
    if (MPI_Recv(&i, 1, MPI_LONG, 0, TAG_WORK, MPI_COMM_WORLD, MPI_STATUS_IGNORE) != MPI_SUCCESS) return -1;
    if (i < 0) return 0;
    msg[0] = i;
    msg[1] = run_member(sw, (size_t)i, NULL); /* under mpirun, the launcher handles signals */
    if (MPI_Send(msg, 2, MPI_LONG, 0, TAG_DONE, MPI_COMM_WORLD) != MPI_SUCCESS) return -1;
  }
}

static int init(int *argc, char ***argv, int *rank, int *size) {
  return MPI_Init(argc, argv) == MPI_SUCCESS && MPI_Comm_rank(MPI_COMM_WORLD, rank) == MPI_SUCCESS &&
                 MPI_Comm_size(MPI_COMM_WORLD, size) == MPI_SUCCESS
             ? 0
             : -1;
}

static int allreduce_max(int value) {
  int all = value;
  MPI_Allreduce(&value, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return all;
}

static void finalize(void) { MPI_Finalize(); }

/* the module's one exported symbol (output/module.h) */
__attribute__((visibility("default"))) const sc_mpi_module sc_module_mpi = {SC_MODULE_HEADER(sc_mpi_module), init,
                                                                            allreduce_max, finalize, deal};
