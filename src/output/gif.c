/* Animated GIF from the PNG frames PLplot drew (gif.h). The frames are read
 * back rather than drawn again into gd images: PLplot's maps, colour bars
 * and fitted texts are the pictures, and a second renderer would drift from
 * them. Each frame gets its own 256-colour palette (viridis over a whole
 * page does not fit one global table well). */
#include "output/gif.h"

#include <gd.h>
#include <stdio.h>
#include <string.h>

/* path read as a palette image, or NULL with err set */
static gdImagePtr read_frame(const char *path, char *err, size_t errlen) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    snprintf(err, errlen, "%s: cannot open", path);
    return NULL;
  }
  gdImagePtr im = gdImageCreateFromPng(f);
  fclose(f);
  if (!im) {
    snprintf(err, errlen, "%s: not a PNG libgd can read", path);
    return NULL;
  }
  if (!gdImageTrueColor(im)) return im;
  gdImagePtr pal = gdImageCreatePaletteFromTrueColor(im, 0, 256);
  gdImageDestroy(im);
  if (!pal) snprintf(err, errlen, "%s: cannot reduce to 256 colours", path);
  return pal;
}

int sc_gif_from_pngs(const char *const *pngs, int n, int delay_cs, const char *gif_path, char *err, size_t errlen) {
  if (n < 1) {
    snprintf(err, errlen, "%s: no frames", gif_path);
    return 3;
  }
  char tmp[4096];
  if (snprintf(tmp, sizeof tmp, "%s.part", gif_path) >= (int)sizeof tmp) {
    snprintf(err, errlen, "%s: path too long", gif_path);
    return 3;
  }
  FILE *out = fopen(tmp, "wb");
  if (!out) {
    snprintf(err, errlen, "%s: cannot write", tmp);
    return 3;
  }
  int rc = 0, w = 0, h = 0;
  for (int k = 0; k < n && !rc; k++) {
    gdImagePtr im = read_frame(pngs[k], err, errlen);
    if (!im) {
      rc = 3;
      break;
    }
    if (k == 0) {
      w = gdImageSX(im), h = gdImageSY(im);
      gdImageGifAnimBegin(im, out, 0, 0); /* no global colour table; loop forever */
    } else if (gdImageSX(im) != w || gdImageSY(im) != h) {
      snprintf(err, errlen, "%s: %dx%d, the first frame is %dx%d", pngs[k], gdImageSX(im), gdImageSY(im), w, h);
      rc = 3;
    }
    if (!rc) gdImageGifAnimAdd(im, out, 1, 0, 0, delay_cs, gdDisposalNone, NULL);
    gdImageDestroy(im);
  }
  if (!rc) gdImageGifAnimEnd(out);
  if (ferror(out)) {
    if (!rc) snprintf(err, errlen, "%s: write failed", tmp);
    rc = 3;
  }
  if (fclose(out) && !rc) {
    snprintf(err, errlen, "%s: write failed", tmp);
    rc = 3;
  }
  if (!rc && rename(tmp, gif_path)) {
    snprintf(err, errlen, "%s: cannot rename to %s", tmp, gif_path);
    rc = 3;
  }
  if (rc) remove(tmp);
  return rc;
}
