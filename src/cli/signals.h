/* SIGINT, SIGTERM and SIGUSR1 (which schedulers send before a time limit)
 * stop a run or a sweep cleanly: the run finishes its step, writes a
 * checkpoint and its outputs, and exits 128 + the signal. The same signal
 * again within a second is taken for the same request (timeout(1) sends it
 * to the process and then to its group); after that, or another signal,
 * ends the process at once. */
#ifndef SC_CLI_SIGNALS_H
#define SC_CLI_SIGNALS_H

#include <signal.h>

/* Installs the handlers; the flag they set (the signal's number), for sc_run_options.stop. */
const volatile sig_atomic_t *sc_cli_catch_stop_signals(void);

#endif
