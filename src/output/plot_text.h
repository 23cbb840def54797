/* Text that fits its place in a picture (plot.c, lines.c). Every title, axis
 * label, legend entry and page heading is measured with PLplot's plstrl (its
 * length in mm at the current character height) against the room it has,
 * and wrapped onto a second line, or shortened with "...", when it would be
 * clipped: a long scene or species name must not run off the page.
 *
 * With SEGCRUSH_PLOT_TEXT_LOG=FILE every text drawn through these helpers is
 * appended to FILE as "room_mm<TAB>width_mm<TAB>kind<TAB>text" (the picture
 * test reads it). Header-only (static inline): used by the two files of the
 * plot module alone. */
#ifndef SC_OUTPUT_PLOT_TEXT_H
#define SC_OUTPUT_PLOT_TEXT_H

#include <plplot/plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { PT_MAX = 512 };

/* The length of text in mm at the current character height, as PLplot
 * measures it (plstrl, with the driver's own font metrics). plstrl itself
 * is not exported by Debian's libplplot, but pllegend measures every entry
 * with it and returns the legend's width: a one-entry legend with no line
 * sample, no offset and no box, drawn in the background colour above the
 * page (where nothing shows). Its width is the text's plus a constant
 * margin, found from "n" and "nn" (an empty text is not measured at all:
 * the driver would report the previous text's length). */
static inline double pt_legend_width(const char *text, double scale) {
  PLINT opt[1] = {PL_LEGEND_NONE}, tcol[1] = {0};
  const char *texts[1] = {text};
  PLFLT w = 0, h = 0;
  pllegend(&w, &h, 0, PL_POSITION_SUBPAGE | PL_POSITION_LEFT | PL_POSITION_TOP | PL_POSITION_OUTSIDE, 0, 1.0, 0, 0, 0,
           1, 0, 0, 1, opt, 0, scale, 1.0, 0, tcol, texts, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL,
           NULL);
  return w;
}
static inline double pt_strl(const char *text) {
  if (!text || !*text) return 0;
  PLFLT x0, x1, y0, y1, def, ht;
  plgspa(&x0, &x1, &y0, &y1);
  plgchr(&def, &ht); /* pllegend's text scale is relative to the default height */
  const double scale = ht / def;
  const double w = pt_legend_width(text, scale), n1 = pt_legend_width("n", scale), n2 = pt_legend_width("nn", scale);
  plschr(0, scale); /* pllegend leaves the default height behind */
  return (w - (2 * n1 - n2)) * (x1 - x0);
}

static inline void pt_log(double room, double width, const char *kind, const char *text) {
  const char *path = getenv("SEGCRUSH_PLOT_TEXT_LOG");
  if (!path || !*path) return;
  FILE *f = fopen(path, "a");
  if (!f) return;
  fprintf(f, "%.3f\t%.3f\t%s\t%s\n", room, width, kind, text);
  fclose(f);
}

/* The page (the one subpage) in mm, and the current viewport in mm. */
static inline void pt_page(double *w, double *h) {
  PLFLT x0, x1, y0, y1;
  plgspa(&x0, &x1, &y0, &y1);
  *w = x1 - x0, *h = y1 - y0;
}
static inline void pt_viewport(double *x0, double *x1, double *y0, double *y1) {
  double w, h;
  PLFLT a, b, c, d;
  pt_page(&w, &h);
  plgvpd(&a, &b, &c, &d);
  *x0 = a * w, *x1 = b * w, *y0 = c * h, *y1 = d * h;
}

/* out: text within room mm, shortened when it does not fit by putting "..."
 * for its middle: the start and the end stay (two long names that differ
 * only at the end stay apart). */
static inline int pt_cut_ok(const char *text, size_t n) {
  if ((text[n] & 0xC0) == 0x80) return 0;                     /* inside a UTF-8 character */
  return !(n > 0 && text[n - 1] == '#') && !(n > 1 && text[n - 2] == '#'); /* or a PLplot escape (#gf) */
}
static inline void pt_shorten(const char *text, double room, char *out) {
  snprintf(out, PT_MAX, "%s", text);
  if (pt_strl(out) <= room) return;
  const size_t len = strlen(text) < PT_MAX - 8 ? strlen(text) : PT_MAX - 8;
  for (size_t keep = len - 1; keep > 0; keep--) {
    size_t head = (keep * 3 + 4) / 5, tail = keep - head;
    while (head > 0 && !pt_cut_ok(text, head)) head--;
    while (tail > 0 && !pt_cut_ok(text, len - tail)) tail--;
    snprintf(out, PT_MAX, "%.*s...%s", (int)head, text, text + len - tail);
    if (pt_strl(out) <= room) return;
  }
  snprintf(out, PT_MAX, "...");
}

/* text in one line, or two, each within room mm: split at a blank (which
 * goes) or after a '_', '-', '/' or ',' (which stays), the split whose
 * longer line is shortest; when no split fits both, the first line the
 * longest start that fits (at a break if one fits, else anywhere) and the
 * second the rest shortened with "...". The number of lines (1 or 2). */
static inline int pt_fit(const char *text, double room, char line[2][PT_MAX]) {
  snprintf(line[0], PT_MAX, "%s", text);
  line[1][0] = 0;
  if (pt_strl(text) <= room) return 1;
  const size_t len = strlen(text) < PT_MAX - 1 ? strlen(text) : PT_MAX - 1;
  double best = -1;
  size_t cut = 0, first = 0; /* first: the longest start that fits at a break */
  char a[PT_MAX], b[PT_MAX];
  for (size_t k = 1; k < len; k++) {
    const int blank = text[k] == ' ', after = strchr("_-/,", text[k - 1]) != NULL;
    if (!blank && !after) continue;
    snprintf(a, sizeof a, "%.*s", (int)k, text);
    const double wa = pt_strl(a);
    if (wa > room) break; /* longer starts are longer still */
    snprintf(b, sizeof b, "%s", text + k + blank);
    const double wb = pt_strl(b), w = wa > wb ? wa : wb;
    if (wb <= room && (best < 0 || w < best)) best = w, cut = k;
    first = k;
  }
  if (!cut && !first) /* no break fits: cut inside the first word */
    for (first = len - 1; first > 1; first--) {
      if ((text[first] & 0xC0) == 0x80) continue;
      snprintf(a, sizeof a, "%.*s", (int)first, text);
      if (pt_strl(a) <= room) break;
    }
  if (!cut) cut = first;
  snprintf(line[0], PT_MAX, "%.*s", (int)cut, text);
  pt_shorten(text + cut + (text[cut] == ' '), room, line[1]);
  return 2;
}

/* A title above the current viewport, centred on it, within the page (2 mm
 * from each edge) or within room_mm if that is given (> 0); two lines when
 * it needs them, with smaller characters if two do not fit above the
 * viewport. Replaces pllab's title. */
static inline void pt_title(const char *title, double room_mm) {
  if (!title || !*title) return;
  double w, h, x0, x1, y0, y1;
  pt_page(&w, &h);
  pt_viewport(&x0, &x1, &y0, &y1);
  const double cx = 0.5 * (x0 + x1), page_room = 2 * ((cx < w - cx ? cx : w - cx) - 2);
  const double room = room_mm > 0 && room_mm < page_room ? room_mm : page_room;
  char line[2][PT_MAX];
  PLFLT def, ht;
  plgchr(&def, &ht);
  /* two lines need 4.2 character heights above the viewport; smaller
   * characters, down to 0.7 of them, before the second line is shortened */
  const double margin = h - y1;
  double scale = margin >= 4.2 * ht ? 1 : margin / (4.2 * ht);
  int n = pt_fit(title, room, line);
  while (n == 2 && scale > 0.7) {
    plschr(0, scale * ht / def);
    n = pt_fit(title, room, line);
    if (strlen(line[0]) + strlen(line[1]) + 1 >= strlen(title)) break; /* nothing shortened */
    scale *= 0.92;
  }
  if (n == 1) {
    plmtex("t", 2.0, 0.5, 0.5, line[0]);
  } else {
    plmtex("t", 3.1, 0.5, 0.5, line[0]);
    plmtex("t", 1.7, 0.5, 0.5, line[1]);
  }
  for (int k = 0; k < n; k++) pt_log(room, pt_strl(line[k]), "title", line[k]);
  plschr(0, ht / def);
}

/* Axis labels within the viewport's width (x) and height (y); pllab's
 * placement. Either may be NULL or empty. */
static inline void pt_axis_labels(const char *xlabel, const char *ylabel) {
  double x0, x1, y0, y1;
  pt_viewport(&x0, &x1, &y0, &y1);
  char out[PT_MAX];
  if (xlabel && *xlabel) {
    pt_shorten(xlabel, x1 - x0, out);
    plmtex("b", 3.2, 0.5, 0.5, out);
    pt_log(x1 - x0, pt_strl(out), "xlabel", out);
  }
  if (ylabel && *ylabel) {
    pt_shorten(ylabel, y1 - y0, out);
    plmtex("l", 5.0, 0.5, 0.5, out);
    pt_log(y1 - y0, pt_strl(out), "ylabel", out);
  }
}

/* A y label disp character heights left of the viewport (pllab's is 5.0),
 * clear of longer tick labels; shortened to the viewport's height. */
static inline void pt_ylabel_at(const char *ylabel, double disp) {
  double x0, x1, y0, y1;
  pt_viewport(&x0, &x1, &y0, &y1);
  char out[PT_MAX];
  if (!ylabel || !*ylabel) return;
  pt_shorten(ylabel, y1 - y0, out);
  plmtex("l", disp, 0.5, 0.5, out);
  pt_log(y1 - y0, pt_strl(out), "ylabel", out);
}

/* pllab with every text fitted: the title centred over the viewport. */
static inline void pt_lab(const char *xlabel, const char *ylabel, const char *title) {
  pt_axis_labels(xlabel, ylabel);
  pt_title(title, 0);
}

/* Legend entries for a legend right of the viewport (PL_POSITION_RIGHT |
 * PL_POSITION_OUTSIDE of the viewport, or of the subpage level with it):
 * each entry shortened to what fits between the viewport's right edge and
 * the page's, less the legend's offset and line sample (fractions of the
 * page width) and its text at text_scale. buf holds n shortened copies;
 * text[k] is pointed at them. */
static inline void pt_legend_texts(const char **text, char (*buf)[PT_MAX], int n, double offset, double plot_width,
                                   double text_scale) {
  double w, h, x0, x1, y0, y1;
  PLFLT def, ht;
  pt_page(&w, &h);
  pt_viewport(&x0, &x1, &y0, &y1);
  plgchr(&def, &ht);
  plschr(0, text_scale * ht / def);
  PLFLT cw, ch;
  plgchr(&cw, &ch);
  /* the box's inner margins and the gap between sample and text: about three characters */
  const double room = w - x1 - (offset + plot_width) * w - 3 * ch - 2;
  for (int k = 0; k < n; k++) {
    pt_shorten(text[k] ? text[k] : "", room, buf[k]);
    pt_log(room, pt_strl(buf[k]), "legend", buf[k]);
    text[k] = buf[k];
  }
  plschr(0, ht / def);
}

/* A heading centred across the page at height y (normalised), at most
 * char_scale; smaller, down to 0.7 of it, or then on two lines 1.3
 * character heights apart around y, when it does not fit in the page's
 * width less 2 mm each side. */
static inline void pt_heading(const char *text, double y, double char_scale) {
  double w, h;
  plschr(0, char_scale);
  pt_page(&w, &h);
  const double room = w - 4;
  double scale = char_scale;
  while (pt_strl(text) > room && scale > 0.7 * char_scale) plschr(0, scale *= 0.95);
  char line[2][PT_MAX];
  const int n = pt_fit(text, room, line);
  PLFLT def, ht;
  plgchr(&def, &ht);
  const double dy = 1.3 * ht / h;
  plptex(0.5, n == 1 ? y : y + 0.5 * dy, 1, 0, 0.5, line[0]);
  if (n == 2) plptex(0.5, y - 0.5 * dy, 1, 0, 0.5, line[1]);
  for (int k = 0; k < n; k++) pt_log(room, pt_strl(line[k]), "heading", line[k]);
}

#endif
