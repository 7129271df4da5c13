#include "liggghts_pile.h"

#include <criterion/criterion.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

/* Skips to the line after "ITEM: <item>"; false at the end of the file. */
static bool skip_to(FILE *f, const char *item) {
  char line[1024];
  while (fgets(line, sizeof line, f))
    if (strncmp(line, "ITEM: ", 6) == 0 && strncmp(line + 6, item, strlen(item)) == 0) return true;
  return false;
}

/* The grains and the walls' springs; returns the wall rows written to h. */
static int convert_grains(const char *pile_dump, FILE *g, FILE *h, int n_grains) {
  FILE *in = fopen(pile_dump, "r");
  cr_assert_not_null(in, "%s: no pile from LIGGGHTS", pile_dump);
  cr_assert(skip_to(in, "ATOMS"), "%s: no frame", pile_dump);
  static const char *wall[2] = {"tube", "tube_bottom"};
  int rows = 0;
  for (int i = 0; i < n_grains; i++) {
    int id;
    double v[16];
    cr_assert_eq(fscanf(in, "%d", &id), 1);
    for (int c = 0; c < 16; c++) cr_assert_eq(fscanf(in, "%lf", &v[c]), 1);
    cr_assert_eq(id, i + 1, "%s: not sorted by id", pile_dump);
    for (int c = 0; c < 10; c++) fprintf(g, c < 9 ? "%.17g," : "%.17g\n", v[c]);
    for (int w = 0; w < 2; w++) {
      const double *s = v + 10 + 3 * w;
      if (s[0] != 0 || s[1] != 0 || s[2] != 0)
        fprintf(h, "%d,%s,%.17g,%.17g,%.17g\n", id, wall[w], s[0], s[1], s[2]), rows++;
    }
  }
  fclose(in);
  return rows;
}

/* The grain pairs' springs; returns the rows written to h. */
static int convert_pairs(const char *pairs_dump, FILE *h) {
  FILE *in = fopen(pairs_dump, "r");
  cr_assert_not_null(in, "%s: no springs from LIGGGHTS", pairs_dump);
  int rows = 0;
  while (skip_to(in, "NUMBER OF ENTRIES")) {
    long n;
    cr_assert_eq(fscanf(in, "%ld", &n), 1);
    cr_assert(skip_to(in, "ENTRIES"));
    for (long k = 0; k < n; k++) {
      double a, b, s[3];
      cr_assert_eq(fscanf(in, "%lf %lf %lf %lf %lf", &a, &b, &s[0], &s[1], &s[2]), 5);
      fprintf(h, "%ld,%ld,%.17g,%.17g,%.17g\n", lround(a), lround(b), s[0], s[1], s[2]);
      rows++;
    }
  }
  fclose(in);
  return rows;
}

int lp_convert(const char *pile_dump, const char *pairs_dump, const char *csv, const char *hist, int n_grains,
               int *pair_rows) {
  FILE *g = fopen(csv, "w"), *h = fopen(hist, "w");
  cr_assert(g && h, "cannot write %s or %s", csv, hist);
  fprintf(g, "# LIGGGHTS 3.8's pile (%s)\n", pile_dump);
  fprintf(h, "# LIGGGHTS 3.8's contact history (%s, %s)\n", pairs_dump, pile_dump);
  const int walls = convert_grains(pile_dump, g, h, n_grains);
  *pair_rows = convert_pairs(pairs_dump, h);
  cr_assert_eq(fclose(g), 0);
  cr_assert_eq(fclose(h), 0);
  return walls + *pair_rows;
}
