#include "signals.h"

#include <string.h>
#include <time.h>

/* The signal that asks a run to stop, and when it came. The one variable at
 * file scope: a signal handler reaches the program through nothing else.
 * The run polls the signal through sc_run_options.stop. */
static struct {
  volatile sig_atomic_t signal;
  struct timespec first;
} stop_request;

/* seconds from a to b */
static double elapsed(const struct timespec *a, const struct timespec *b) {
  return (double)(b->tv_sec - a->tv_sec) + 1e-9 * (double)(b->tv_nsec - a->tv_nsec);
}

static void on_signal(int sig) {
  struct timespec now;
  clock_gettime(CLOCK_MONOTONIC, &now); /* async-signal-safe */
  if (stop_request.signal) {
    /* the same signal again within a second is the same request delivered
     * twice (timeout(1) signals the process, then its group); a later one,
     * or another signal, stops at once, as the signal would */
    if (sig == stop_request.signal && elapsed(&stop_request.first, &now) < 1.0) return;
    signal(sig, SIG_DFL);
    raise(sig);
    return;
  }
  stop_request.first = now;
  stop_request.signal = sig;
}

/* no SA_RESTART: a sweep waiting for its members is woken to pass the signal on */
const volatile sig_atomic_t *sc_cli_catch_stop_signals(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  const int sigs[] = {SIGINT, SIGTERM, SIGUSR1};
  /* one handler at a time: first and signal are written by one of them only */
  for (size_t k = 0; k < sizeof sigs / sizeof sigs[0]; k++) sigaddset(&sa.sa_mask, sigs[k]);
  for (size_t k = 0; k < sizeof sigs / sizeof sigs[0]; k++) sigaction(sigs[k], &sa, NULL);
  return &stop_request.signal;
}
