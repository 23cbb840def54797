/* An animated GIF from PNG frames, with libgd (plot module only: gif.c is
 * built into segcrush_plot.so, so a run that draws nothing never loads libgd). */
#ifndef SC_OUTPUT_GIF_H
#define SC_OUTPUT_GIF_H

#include <stddef.h>

/* Writes gif_path from the n PNG files (all of one size), each shown
 * delay_cs hundredths of a second, looping forever. Written to a temporary
 * name and renamed, so a failure leaves no partial GIF. 0, or 3 with err set. */
int sc_gif_from_pngs(const char *const *pngs, int n, int delay_cs, const char *gif_path, char *err, size_t errlen);

#endif
