/* DIR/segcrush.manifest: the files segcrush itself wrote into an output
 * directory, one path (relative to DIR) a line. A run removes an earlier
 * run's files only through it, never anything else in the directory, and
 * never a file the scene reads. A line "kept<TAB>NAME" is a picture that
 * segcrush plot --out put there: segcrush's own (so it may be drawn over
 * again), but no run's to remove. Manifests without such lines read as
 * before. */
#ifndef SC_MANIFEST_H
#define SC_MANIFEST_H

#include <stddef.h>

/* Removes every file the manifest of dir lists, except those whose real
 * path is one of the n inputs (absolute paths; NULL entries are skipped),
 * then the manifest itself (all but its kept lines). A directory without a manifest is left alone. */
void sc_manifest_clear(const char *dir, const char *const *inputs, int n);

/* Adds the n names (relative to dir) to dir's manifest. 0, or -1 with err set. */
int sc_manifest_add(const char *dir, const char *const *names, int n, char *err, size_t errlen);

/* Pictures are drawn into a staging directory and then put in place under
 * the rule of a run's files: sc_manifest_stage makes dir/.segcrush-pictures-
 * XXXXXX (its path into stage; 0, or -1 with err set). sc_manifest_place
 * moves every file drawn there (subdirectories too) to dir/sub/ (sub "" :
 * dir itself), each added to dir's manifest (as kept when keep is 1);
 * when one of their names is taken by a file that dir's manifest does not
 * list (the user's), it moves none and returns -2 with err naming it; -1
 * when a move fails. A run directory whose manifest lists its files but no
 * picture under plots/ (written by a version that did not list them) owns
 * the taken names under plots/ that are pictures being placed. The stage
 * is removed either way (and by sc_manifest_unstage, after a failed draw). */
int sc_manifest_stage(const char *dir, char *stage, size_t len, char *err, size_t errlen);
int sc_manifest_place(const char *dir, const char *sub, const char *stage, int keep, char *err, size_t errlen);
void sc_manifest_unstage(const char *stage);

/* The first of the n names (relative to dir) that is there but not in dir's
 * manifest: a file of the user's that a run must not write over. -1 when
 * there is none. */
int sc_manifest_foreign(const char *dir, const char *const *names, int n);

/* 1 when dir/name is the file at one of the n input paths. */
int sc_manifest_is_input(const char *dir, const char *name, const char *const *inputs, int n);

/* 1 when path (which need not exist) is dir or lies under it, with its
 * path relative to dir in rel ("" for dir itself); 0 otherwise. */
int sc_manifest_within(const char *dir, const char *path, char *rel, size_t len);

#endif
