/* run.nc holds exactly what column.csv holds (bit for bit), with its
 * coordinates and species; while the run goes on only run.nc.tmp exists. */
#include <math.h>
#include <netcdf.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "segcrush/segcrush.h"
#include "support.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int checked_during_run = 0;

static void hook(void *data, double t, int part, double *ydot, int ncells, int m) {
  (void)ydot, (void)ncells, (void)m, (void)part;
  const char *dir = data;
  if (t > 0.05 && !checked_during_run) {
    char a[256], b[256];
    snprintf(a, sizeof a, "%s/run.nc", dir);
    snprintf(b, sizeof b, "%s/run.nc.tmp", dir);
    EXPECT(access(a, F_OK) != 0 && access(b, F_OK) == 0, "during the run only run.nc.tmp exists");
    checked_during_run = 1;
  }
}

/* 2D: phi_field(time, species, z, x) equals field.csv to the last bit, phi
 * is the central column, and u(time, z) is the profile at the cell centres. */
static void test_2d(void) {
  const char *sets[] = {"output.dir=out_netcdf2d", "output.format=both", "output.field=true"};
  sc_scene *s = t_scene("name: nc2\nspecies: {sizes: [1.5, 1.0], names: [L, S]}\nparams: {C: 2, D: 0.1, P0: 0.2}\n"
                        "grid: {nz: 6, nx: 5, lx: 1}\ninitial: {phi: [0.2, 0.8], patches: [{x: [0, 0.4], z: [0, 0.5], phi: [0.9, 0.1]}]}\n"
                        "velocity: {profile: cyclic, U: 0.5, T: 0.1}\n"
                        "time: {t_end: 0.05, output_dt: 0.01}\nsolver: {method: heun, dt: 0.0005}\n",
                        sets, 3);
  const sc_config *c = sc_scene_config(s);
  sc_run_options opt = {.quiet = 1};
  sc_run_report rep;
  char err[1024];
  EXPECT(sc_run(s, &opt, &rep, err, sizeof err) == SC_OK, "%s", err);
  int ncid, dim, var;
  size_t nt = 0, nx = 0;
  EXPECT(nc_open("out_netcdf2d/run.nc", NC_NOWRITE, &ncid) == NC_NOERR, "open 2D run.nc");
  nc_inq_dimid(ncid, "time", &dim), nc_inq_dimlen(ncid, dim, &nt);
  EXPECT(nc_inq_dimid(ncid, "x", &dim) == NC_NOERR && nc_inq_dimlen(ncid, dim, &nx) == NC_NOERR && nx == 5, "x dimension");
  if (nt != 6 || nx != 5) {
    nc_close(ncid);
    sc_scene_free(&s);
    return;
  }
  double field[6 * 2 * 6 * 5], col[6 * 2 * 6], u[6 * 6], t[6];
  EXPECT(nc_inq_varid(ncid, "phi_field", &var) == NC_NOERR && nc_get_var_double(ncid, var, field) == NC_NOERR, "phi_field");
  nc_inq_varid(ncid, "phi", &var), nc_get_var_double(ncid, var, col);
  nc_inq_varid(ncid, "time", &var), nc_get_var_double(ncid, var, t);
  EXPECT(nc_inq_varid(ncid, "u", &var) == NC_NOERR && nc_get_var_double(ncid, var, u) == NC_NOERR, "u");
  nc_close(ncid);
  long rows = 0, mismatches = 0;
  FILE *f = fopen("out_netcdf2d/field.csv", "r");
  char line[1024];
  if (f && fgets(line, sizeof line, f))
    while (fgets(line, sizeof line, f)) { /* t, column, cell, x, z, L, S */
      char *end;
      const double tv = strtod(line, &end);
      const long j = strtol(end + 1, &end, 10), i = strtol(end + 1, &end, 10);
      strtod(end + 1, &end), strtod(end + 1, &end);
      const long k = rows / 30;
      if (tv != t[k]) mismatches++;
      for (int q = 0; q < 2; q++)
        if (strtod(end + 1, &end) != field[(((size_t)k * 2 + q) * 6 + i) * 5 + j]) mismatches++;
      rows++;
    }
  if (f) fclose(f);
  printf("2D run.nc phi_field against field.csv: %ld rows, %ld values differ\n", rows, mismatches);
  EXPECT(rows == 6 * 30 && mismatches == 0, "%ld rows, %ld mismatches", rows, mismatches);
  /* odd nx: phi is column 2 exactly */
  double worst = 0;
  for (size_t e = 0; e < 6 * 2 * 6; e++) worst = fmax(worst, fabs(col[e] - field[e * 5 + 2]));
  EXPECT(worst == 0, "phi is not the central column: %.3g", worst);
  /* u at the cell centres: u_s(t) (1 - tanh(beta/(pi z)))/(1 - tanh(beta/pi)), written out here */
  for (int k = 0; k < 6; k++)
    for (int i = 0; i < 6; i++) {
      const double z = (i + 0.5) / 6, us = 0.5 * sin(M_PI * t[k] / 0.1), beta = 5 * cos(2 * M_PI * t[k] / 0.1) + 5.5;
      EXPECT_NEAR(u[k * 6 + i], us * (tanh(beta / (M_PI * z)) - 1) / (tanh(beta / M_PI) - 1), 1e-12);
    }
  (void)c;
  sc_scene_free(&s);
}

int main(void) {
  const char *dir = "out_netcdf";
  unlink("out_netcdf/run.nc"); /* from an earlier run of this test */
  const char *sets[] = {"output.dir=out_netcdf", "output.format=both"};
  sc_scene *s = t_scene("name: nc\nspecies: {sizes: [1.5, 1.2, 1.0], names: [L, M, S]}\nparams: {C: 2, D: 0.2, P0: 0.5}\n"
                        "grid: {nz: 12}\ninitial: {layers: [{top: 0.5, phi: [0.6, 0.3, 0.1]}, {top: 1, phi: [0.1, 0.2, 0.7]}]}\n"
                        "time: {t_end: 0.2, output_dt: 0.02}\nsolver: {method: heun, dt: 0.001}\n",
                        sets, 2);
  sc_run_options opt = {.quiet = 1, .rhs_hook = hook, .hook_data = (void *)dir};
  sc_run_report rep;
  char err[1024];
  EXPECT(sc_run(s, &opt, &rep, err, sizeof err) == SC_OK, "%s", err);
  EXPECT(checked_during_run, "the hook ran");

  int ncid, dim, var;
  size_t nt = 0, ns = 0, nz = 0;
  EXPECT(nc_open("out_netcdf/run.nc", NC_NOWRITE, &ncid) == NC_NOERR, "open run.nc");
  nc_inq_dimid(ncid, "time", &dim), nc_inq_dimlen(ncid, dim, &nt);
  nc_inq_dimid(ncid, "species", &dim), nc_inq_dimlen(ncid, dim, &ns);
  nc_inq_dimid(ncid, "z", &dim), nc_inq_dimlen(ncid, dim, &nz);
  EXPECT(nt == 11 && ns == 3 && nz == 12, "dimensions %zu %zu %zu", nt, ns, nz);
  if (nt != 11 || ns != 3 || nz != 12) return t_finish("test_netcdf"); /* the reads below assume them */
  double *phi = malloc(nt * ns * nz * sizeof *phi), t[11], z[12], sizes[3];
  nc_inq_varid(ncid, "phi", &var), nc_get_var_double(ncid, var, phi);
  nc_inq_varid(ncid, "time", &var), nc_get_var_double(ncid, var, t);
  nc_inq_varid(ncid, "z", &var), nc_get_var_double(ncid, var, z);
  nc_inq_varid(ncid, "species_size", &var), nc_get_var_double(ncid, var, sizes);
  char *names[3];
  nc_inq_varid(ncid, "species", &var), nc_get_var_string(ncid, var, names);
  EXPECT(!strcmp(names[0], "L") && !strcmp(names[2], "S") && sizes[1] == 1.2, "species %s %s %g", names[0], names[2],
         sizes[1]);
  nc_free_string(3, names);
  double P0 = 0;
  EXPECT(nc_get_att_double(ncid, NC_GLOBAL, "P0", &P0) == NC_NOERR && P0 == 0.5, "P0 attribute");
  size_t slen = 0;
  EXPECT(nc_inq_attlen(ncid, NC_GLOBAL, "scene", &slen) == NC_NOERR && slen > 100, "scene attribute");
  nc_close(ncid);

  /* compare with column.csv, value by value, to the last bit */
  FILE *f = fopen("out_netcdf/column.csv", "r");
  char line[1024];
  long rows = 0, mismatches = 0;
  if (f && fgets(line, sizeof line, f))
    while (fgets(line, sizeof line, f)) {
      const long k = rows / 12, i = rows % 12;
      char *p = line, *end;
      const double tv = strtod(p, &end);
      const double zv = strtod(end + 1, &end);
      if (tv != t[k] || zv != z[i]) mismatches++;
      for (int q = 0; q < 3; q++) {
        const double v = strtod(end + 1, &end);
        if (v != phi[((size_t)k * 3 + q) * 12 + i]) mismatches++;
      }
      rows++;
    }
  if (f) fclose(f);
  printf("run.nc against column.csv: %ld rows, %ld values differ\n", rows, mismatches);
  EXPECT(rows == 11 * 12 && mismatches == 0, "%ld rows, %ld mismatches", rows, mismatches);
  EXPECT(access("out_netcdf/run.nc.tmp", F_OK) != 0, "no temporary file left");
  free(phi);
  sc_scene_free(&s);
  test_2d();
  return t_finish("test_netcdf");
}
