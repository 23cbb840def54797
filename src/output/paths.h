/* Paths of output files: shared by the core and segcrush_plot.so. */
#ifndef SC_PATHS_H
#define SC_PATHS_H

#include <stddef.h>
#include <stdio.h>

/* mkdir -p; 0 or -1 with err set. */
int sc_mkdir_p(const char *path, char *err, size_t errlen);
/* Joins dir and name into buf; -1 when it does not fit. */
int sc_path_join(char *buf, size_t len, const char *dir, const char *name);
/* fsync of a file (directory 0) or of a directory (1, after a rename or
 * remove in it) by name; 0, or -1 with errno set. */
int sc_sync_path(const char *path, int directory);

/* fopen of an input (mode "r", "rb" or "r+") that is a regular file of at
 * most max_bytes (0: any size). A FIFO, a device, a directory or a socket
 * is refused, and opening one never blocks (a FIFO without a writer would
 * wait in open() forever). NULL with err saying why, what the path names. */
FILE *sc_fopen_regular(const char *path, const char *mode, size_t max_bytes, const char *what, char *err,
                       size_t errlen);
/* The first n bytes of s (or up to its NUL) as text for a message: printable
 * ASCII and valid UTF-8 as they are, every other byte as \xNN; always
 * NUL-terminated in buf (len > 0), cut short with "..." when it does not fit.
 * Returns buf. */
char *sc_escape_text(char *buf, size_t len, const char *s, size_t n);
/* Names cut short for a message stay text: the bytes of s's longest prefix
 * of at most max bytes that does not end inside a UTF-8 character; the
 * bytes of the character at p (1 for ASCII or a byte that starts none);
 * and s with a character that a full buffer cut short at its end dropped. */
int sc_utf8_prefix(const char *s, size_t max);
int sc_utf8_char_len(const char *p);
void sc_utf8_trim(char *s);

/* 1 when writing into dir would put a run's files among many of the user's:
 * the file system's root, the home directory ($HOME or the account's) or a
 * directory above it, compared by their real paths (a dir that does not
 * exist is none of them); what says which. */
int sc_out_dir_dangerous(const char *dir, char *what, size_t len);

/* An advisory lock (flock) on the output directory dir, held until
 * sc_dir_unlock: DIR/segcrush.lock, which holds the holder's pid (a kill
 * releases the lock; the file it leaves is taken over). Returns the lock's
 * descriptor; -2 with err naming the holder's pid when another process
 * holds it; -1 with err set when it cannot be made. */
int sc_dir_lock(const char *dir, char *err, size_t errlen);
/* Removes the lock file and releases the lock (fd < 0: nothing). */
void sc_dir_unlock(const char *dir, int fd);

#endif
