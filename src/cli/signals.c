#include "signals.h"

#include <string.h>

/* The signal that asks a run to stop. The one variable at file scope: a
 * signal handler reaches the program through nothing else. The run polls it
 * through sc_run_options.stop. */
static volatile sig_atomic_t stop_signal;

static void on_signal(int sig) {
  if (stop_signal) { /* a second signal while stopping: stop at once, as the signal would */
    signal(sig, SIG_DFL);
    raise(sig);
    return;
  }
  stop_signal = sig;
}

/* no SA_RESTART: a sweep waiting for its members is woken to pass the signal on */
const volatile sig_atomic_t *sc_cli_catch_stop_signals(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  const int sigs[] = {SIGINT, SIGTERM, SIGUSR1};
  for (size_t k = 0; k < sizeof sigs / sizeof sigs[0]; k++) sigaction(sigs[k], &sa, NULL);
  return &stop_signal;
}

