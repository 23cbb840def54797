/* Benchmark (not a test): what a command-line run costs beyond its
 * simulation (docs/performance.md, "Start-up and number writing").
 *   bench_cli SEGCRUSH SCENE [repeats] [--set key=value]...
 * prints, best (least) of `repeats` (default 5) each:
 *   in-process  the scene's simulation in this process, outputs kept in
 *               memory (sc_simulate: operator, integrator, every check),
 *               the scene already loaded;
 *   cli         `SEGCRUSH run SCENE --quiet --out DIR` plus the --set given,
 *               from fork to exit, and its ratio to in-process;
 * each as wall time and as CPU time (user + system: less disturbed by other
 * work on a shared machine, which wall time is not);
 * and, from one more CLI run, the shared objects the process loaded (the
 * dynamic loader's count, LD_DEBUG=libs) and the bytes it wrote. The issue
 * 14 target: cli within 1.5 x in-process for the 10-species thesis case at
 * the field speed:
 *   bench_cli build/segcrush cases/thesis/ten_realistic_D0.1_P0.1.yaml 5 --set solver.local_speed=field */
#include <dirent.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "scene/scene.h"
#include "simulate.h"

static double clock_s(clockid_t id) {
  struct timespec ts;
  clock_gettime(id, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
static double now(void) { return clock_s(CLOCK_MONOTONIC); }

/* user + system time of the children waited for so far */
static double children_cpu(void) {
  struct rusage ru;
  getrusage(RUSAGE_CHILDREN, &ru);
  return (double)(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) + 1e-6 * (double)(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

/* runs argv (NULL-terminated), its output to /dev/null; with ld_log the
 * dynamic loader logs what it loads to ld_log.PID; its exit status, or -1;
 * *cpu (may be NULL): the CPU time it took, user and system */
static int spawn(char *const *argv, const char *ld_log, double *cpu) {
  const double before = children_cpu();
  const pid_t pid = fork();
  if (pid == 0) {
    if (ld_log) setenv("LD_DEBUG", "libs", 1), setenv("LD_DEBUG_OUTPUT", ld_log, 1);
    const int devnull = open("/dev/null", O_WRONLY);
    if (devnull >= 0) dup2(devnull, 1), dup2(devnull, 2);
    execv(argv[0], argv);
    _exit(127);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) < 0) return -1;
  if (cpu) *cpu = children_cpu() - before;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/* bytes of the regular files in dir */
static long dir_bytes(const char *dir) {
  DIR *d = opendir(dir);
  long total = 0;
  struct dirent *e;
  while (d && (e = readdir(d))) {
    char path[4096];
    struct stat st;
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    if (stat(path, &st) == 0 && S_ISREG(st.st_mode)) total += (long)st.st_size;
  }
  if (d) closedir(d);
  return total;
}

/* "calling init:" lines of the loader's log files prefix.* (one per object initialised) */
static int count_inits(const char *prefix) {
  char cmd[4200];
  snprintf(cmd, sizeof cmd, "cat %s.* | grep -c 'calling init:'", prefix);
  FILE *p = popen(cmd, "r");
  int n = -1;
  if (p && fscanf(p, "%d", &n) != 1) n = -1;
  if (p) pclose(p);
  return n;
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: bench_cli SEGCRUSH SCENE [repeats] [--set key=value]...\n");
    return 2;
  }
  const int repeat = argc > 3 && argv[3][0] != '-' ? atoi(argv[3]) : 5;
  const char *sets[32] = {0};
  size_t nsets = 0;
  for (int i = 3; i + 1 < argc && nsets < 32; i++)
    if (!strcmp(argv[i], "--set")) sets[nsets++] = argv[++i];
  char err[2048];
  sc_scene *s = NULL;
  if (sc_scene_load(argv[2], sets, nsets, &s, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return 2;
  }
  const sc_config *c = sc_scene_config(s);
  double inproc = 1e300, inproc_cpu = 1e300;
  long nout = 0;
  for (int r = 0; r < repeat; r++) {
    sc_history h = {.frame = (size_t)c->nz * c->n};
    sc_run_report rep;
    const sc_run_options opt = {.quiet = 1};
    const double t0 = now(), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    const sc_status st = sc_simulate(s, &opt, sc_history_sink, NULL, &h, &rep, NULL, 0, NULL, err, sizeof err);
    const double w = now() - t0, cw = clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
    if (cw < inproc_cpu) inproc_cpu = cw;
    free(h.data);
    if (st) {
      fprintf(stderr, "in-process run failed: %s\n", err);
      return 1;
    }
    nout = h.count;
    if (w < inproc) inproc = w;
  }
  char dir[] = "/tmp/bench_cli.XXXXXX";
  if (!mkdtemp(dir)) return 1;
  char out[64], logs[96];
  snprintf(out, sizeof out, "%s/run", dir);
  snprintf(logs, sizeof logs, "%s/ld", dir);
  char *args[80];
  int na = 0;
  args[na++] = argv[1], args[na++] = "run", args[na++] = argv[2], args[na++] = "--quiet", args[na++] = "--out";
  args[na++] = out;
  for (size_t k = 0; k < nsets && na < 76; k++) args[na++] = "--set", args[na++] = (char *)sets[k];
  args[na] = NULL;
  double cli = 1e300, cli_cpu = 1e300;
  for (int r = 0; r < repeat; r++) {
    const double t0 = now();
    double cw;
    const int rc = spawn(args, NULL, &cw);
    const double w = now() - t0;
    if (cw < cli_cpu) cli_cpu = cw;
    if (rc != 0) {
      fprintf(stderr, "%s run exited with %d\n", argv[1], rc);
      return 1;
    }
    if (w < cli) cli = w;
  }
  const long bytes = dir_bytes(out);
  const int objects = spawn(args, logs, NULL) == 0 ? count_inits(logs) : -1; /* once more, with the loader's log */
  printf("%s, %ld outputs, best of %d\n", c->name, nout, repeat);
  printf("                         wall       CPU (user + system)\n");
  printf("in-process simulation  %8.4f s  %8.4f s\n", inproc, inproc_cpu);
  printf("cli run                %8.4f s  %8.4f s  (%.2f x, %.2f x in-process)\n", cli, cli_cpu, cli / inproc,
         cli_cpu / inproc_cpu);
  printf("shared objects loaded  %8d\n", objects);
  printf("bytes written          %8ld\n", bytes);
  char cmd[256];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd)) fprintf(stderr, "could not remove %s\n", dir);
  sc_scene_free(&s);
  return 0;
}
