/* DIR/segcrush.manifest: the files segcrush itself wrote into an output
 * directory, one path (relative to DIR) a line. A run removes an earlier
 * run's files only through it, never anything else in the directory, and
 * never a file the scene reads. */
#ifndef SC_MANIFEST_H
#define SC_MANIFEST_H

#include <stddef.h>
#include <time.h>

/* Removes every file the manifest of dir lists, except those whose real
 * path is one of the n inputs (absolute paths; NULL entries are skipped),
 * then the manifest itself. A directory without a manifest is left alone. */
void sc_manifest_clear(const char *dir, const char *const *inputs, int n);

/* Adds the n names (relative to dir) to dir's manifest. 0, or -1 with err set. */
int sc_manifest_add(const char *dir, const char *const *names, int n, char *err, size_t errlen);

/* Adds every regular file of dir/sub modified at or after since (pictures
 * just drawn there). 0, or -1 with err set. */
int sc_manifest_add_written_since(const char *dir, const char *sub, const struct timespec *since, char *err,
                                  size_t errlen);

/* The first of the n names (relative to dir) that is there but not in dir's
 * manifest: a file of the user's that a run must not write over. -1 when
 * there is none. */
int sc_manifest_foreign(const char *dir, const char *const *names, int n);

/* 1 when dir/name is the file at one of the n input paths. */
int sc_manifest_is_input(const char *dir, const char *name, const char *const *inputs, int n);

#endif
