/* Line pictures on linear axes: the segregation distance over time of
 * several runs (thesis Fig. 3.8). */
#ifndef SC_LINES_H
#define SC_LINES_H
#include <stddef.h>

/* Reads segregation.csv of every run directory and draws one line per run
 * (labelled with the directory's last component) into png. Returns 0; 2
 * when a directory has no readable segregation.csv (nothing written); 3
 * when the picture cannot be written. */
int sc_plot_distance(const char *png, const char *const *dirs, int ndirs, char *err, size_t errlen);

/* The same for a sweep's members, each curve labelled (labels NULL: the
 * directory names) and drawn in a colour-blind-safe colour with its own
 * dash pattern and marker, so that curves are told apart in grey too. At
 * most 64 curves. Same return codes. */
int sc_plot_sweep_distance(const char *png, const char *title, const char *const *dirs, const char *const *labels,
                           int ndirs, char *err, size_t errlen);

#endif
