/* segcrush sweep: the command line of src/sweep/. Under mpirun (and with
 * MPI built in) every rank loads and validates the sweep, rank 0 deals the
 * members and writes the tables. Exit status: 0 every member completed, 1
 * a member failed (the others ran), 2 bad sweep file or command line
 * (nothing written), 3 the sweep's files could not be written. */
#include "cli/batch_args.h"
#include "cli/signals.h"
#include "sweep_cmd.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api.h"
#include "output/module.h"
#include "scene/sweep.h"
#include "simulate.h"
#include "sweep/mpi_module.h"
#include "sweep/sweep.h"

int sc_cli_sweep(int argc, char **argv) {
  sc_sweep_options o = {.jobs = 1, .mpi_size = 1};
  sc_cli_batch_args args;
  const int parsed = sc_cli_batch_args_parse(argc, argv, "sweep", "sweep file", "docs/sweeps.md", 1024, &args);
  const char **sets = args.sets;
  if (parsed) {
    free(sets);
    return parsed;
  }
  const char *path = args.path, *out = args.out;
  const size_t nsets = args.nsets;
  const int jobs_given = args.jobs_given;
  o.jobs = args.jobs, o.plot = args.plot, o.quiet = args.quiet;
  if (sc_cli_under_mpirun()) {
#ifdef SC_HAVE_MPI
    /* MPI is loaded here, for this command under mpirun only (mpi_module.h) */
    char merr[4096];
    o.mpi = sc_module_load("mpi", "segcrush sweep under mpirun", sizeof(sc_mpi_module), NULL, merr, sizeof merr);
    if (!o.mpi || o.mpi->init(&argc, &argv, &o.mpi_rank, &o.mpi_size)) {
      fprintf(stderr, "segcrush: sweep: %s\n", o.mpi ? "MPI_Init failed" : merr);
      free(sets);
      return 2;
    }
#else
    if (sc_cli_mpi_missing("sweep")) {
      free(sets);
      return 2;
    }
#endif
  }
  int rc = 0;
  if (o.mpi_size > 1 && jobs_given && o.jobs > 1) {
    if (o.mpi_rank == 0) fprintf(stderr, "segcrush: sweep: -j and mpirun do not combine; start more ranks instead\n");
    rc = 2;
  }
  char err[4096];
  sc_sweep *sw = NULL;
  if (!rc && sc_sweep_load(path, sets, nsets, out, sc_sweep_prepare_member, &sw, err, sizeof err)) {
    if (o.mpi_rank == 0) fprintf(stderr, "%s\n", err);
    rc = 2;
  }
  if (!rc) {
    if (!o.quiet && o.mpi_rank == 0)
      fprintf(stderr, "segcrush: sweep %s: %zu members, all validated; writing %s\n", sw->name, sw->nmembers,
              sw->out_dir);
    o.sets = sets;
    o.nsets = nsets;
    if (o.mpi_size <= 1) o.stop = sc_cli_catch_stop_signals(); /* under mpirun the launcher has the signals */
    err[0] = 0;
    rc = sc_sweep_execute(sw, &o, err, sizeof err);
    if (rc == 2 || rc == 3) fprintf(stderr, "segcrush: sweep %s: %s\n", sw->name, err);
    else if (rc >= 128)
      fprintf(stderr, "segcrush: sweep %s: stopped by signal %d; the running members checkpointed; run the same "
                      "command again to go on (completed members are skipped, interrupted ones resumed)\n",
              sw->name, rc - 128);
    else if (o.mpi_rank == 0 && !o.quiet)
      fprintf(stderr, "segcrush: sweep %s: %s; wrote %s/sweep.csv, sweep.json\n", sw->name,
              rc ? "some members failed (see sweep.csv)" : "every member completed", sw->out_dir);
  }
  sc_sweep_free(&sw);
  free(sets);
  if (o.mpi) {
    rc = o.mpi->allreduce_max(rc); /* every rank leaves with the sweep's status */
    o.mpi->finalize();
  }
  return rc;
}
