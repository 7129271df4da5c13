/* A pile's contact history in a file (engine/history_file.c, init.history):
 * - a run's pile at release read back with its history (release.csv, release-history.csv) jets
 *   bit for bit as the whole run did; read back without it, it does not;
 * - a history that does not belong to the pile, or is not a history, is refused with exit 2 and a
 *   message naming the file and line. */

#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "h5io.h"
#include "helpers.h"

static const char *SCENE = "studies/scenes/test-process.scene";

TestSuite(history, .timeout = 600);

/* jetsim run SCENE --out dir with the --set assignments sets (NULL-terminated); its exit status
 * and its messages in msg. */
static int run(const char *dir, const char *const *sets, char *msg, int len) {
  char *argv[32] = {(char *)th_jetsim(), "run", (char *)SCENE, "--out", (char *)dir, "--quiet"};
  int k = 6;
  for (int s = 0; sets[s] && k < 30; s++) argv[k++] = "--set", argv[k++] = (char *)sets[s];
  argv[k] = NULL;
  return th_spawn(argv, msg, len);
}

/* A dataset of dir/run.h5, n rows of cols values, malloc'd. */
static double *dataset(const char *dir, const char *name, long *n, int cols) {
  char path[1100];
  snprintf(path, sizeof path, "%s/run.h5", dir);
  js_error err = {0};
  hid_t f = js_h5_open(path, &err);
  cr_assert(f >= 0, "%s", err.msg);
  *n = js_h5_rows(f, name);
  cr_assert(*n > 0, "%s: no %s", path, name);
  double *v = malloc((size_t)*n * cols * sizeof(double));
  cr_assert_not_null(v);
  cr_assert_eq(js_h5_read_doubles(f, name, v, *n, cols, &err), JS_OK, "%s", err.msg);
  H5Fclose(f);
  return v;
}

/* Whether dataset name is the same bits in both runs. */
static bool same_bits(const char *a, const char *b, const char *name, int cols) {
  long na, nb;
  double *va = dataset(a, name, &na, cols), *vb = dataset(b, name, &nb, cols);
  bool same = na == nb && memcmp(va, vb, (size_t)na * cols * sizeof(double)) == 0;
  free(va), free(vb);
  return same;
}

/* The grains are kept in the order of the fill (numerics.sort_every = 0), so that the file run
 * sums every force in the whole run's order: with sorting both runs order the grains by cell
 * from different starting orders, and the sums differ in their last bits. */
Test(history, a_pile_read_back_with_its_history_jets_as_the_whole_run_did) {
  char dir[] = "/tmp/jetsim-history-XXXXXX", whole[300], with[300], without[300], file[400], hist[400],
       msg[8192];
  cr_assert_not_null(mkdtemp(dir));
  snprintf(whole, sizeof whole, "%s/whole", dir);
  snprintf(with, sizeof with, "%s/with", dir);
  snprintf(without, sizeof without, "%s/without", dir);
  const char *whole_sets[] = {"output.release_state=on", "numerics.sort_every=0", NULL};
  cr_assert_eq(run(whole, whole_sets, msg, sizeof msg), 0, "%s", msg);
  snprintf(file, sizeof file, "init.file=%s/release.csv", whole);
  snprintf(hist, sizeof hist, "init.history=%s/release-history.csv", whole);
  const char *with_sets[] = {
      "process.start=release", "init.mode=file", file, hist, "numerics.sort_every=0", NULL};
  cr_assert_eq(run(with, with_sets, msg, sizeof msg), 0, "%s", msg);
  const char *without_sets[] = {"process.start=release", "init.mode=file", file, "numerics.sort_every=0",
                                NULL};
  cr_assert_eq(run(without, without_sets, msg, sizeof msg), 0, "%s", msg);

  char path[400], line[256];
  snprintf(path, sizeof path, "%s/release-history.csv", whole);
  FILE *f = fopen(path, "r");
  cr_assert_not_null(f);
  int pairs = 0, walls = 0;
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#') continue;
    const char *b = strchr(line, ',');
    cr_assert_not_null(b, "%s: %s", path, line);
    if (b[1] >= '0' && b[1] <= '9') {
      pairs++;
    } else {
      walls++;
      cr_expect(strncmp(b + 1, "ball,", 5) != 0, "the ball's contacts are not the pile's: %s", line);
    }
  }
  fclose(f);
  cr_expect(pairs > 300 && walls > 0, "a pressed pile of 300 grains: %d pair and %d wall contacts", pairs,
            walls);

  for (int k = 0; k < 3; k++) {
    const char *name[] = {"jet/e_kin", "jet/L", "final/velocity"};
    cr_expect(same_bits(whole, with, name[k], k == 2 ? 3 : 1),
              "%s: the whole run and the pile read back "
              "with its history differ",
              name[k]);
  }
  long n;
  double *a = dataset(whole, "jet/e_kin", &n, 1), *b = dataset(without, "jet/e_kin", &n, 1);
  cr_expect(fabs(a[1] - b[1]) > 1e-6 * a[1],
            "without its history the pile must jet otherwise: E_k %.9g, %.9g J", a[1], b[1]);
  free(a), free(b);
}

/* init.history rows that are no history of this pile: each refused with exit 2, naming the line. */
Test(history, a_history_that_is_not_the_piles_is_refused_naming_the_line) {
  char dir[] = "/tmp/jetsim-history-XXXXXX", prep[300], out[300], msg[8192];
  cr_assert_not_null(mkdtemp(dir));
  snprintf(prep, sizeof prep, "%s/prep", dir);
  const char *prep_sets[] = {"output.release_state=on", "jet.time=1e-4", NULL};
  cr_assert_eq(run(prep, prep_sets, msg, sizeof msg), 0, "%s", msg);
  char hist[400], first[256] = "";
  snprintf(hist, sizeof hist, "%s/release-history.csv", prep);
  FILE *f = fopen(hist, "r");
  cr_assert_not_null(f);
  while (fgets(first, sizeof first, f) && first[0] == '#') continue;
  fclose(f);
  int a, b;
  cr_assert_eq(sscanf(first, "%d,%d,", &a, &b), 2, "the first row is a pair: %s", first);
  /* the lowest and the highest grain of the pile, which cannot touch */
  char csv[400], line[256], far_row[64];
  snprintf(csv, sizeof csv, "%s/release.csv", prep);
  f = fopen(csv, "r");
  cr_assert_not_null(f);
  int lowest = 0, highest = 0, k = 0;
  double z_lo = INFINITY, z_hi = -INFINITY, x, y, z;
  while (fgets(line, sizeof line, f))
    if (line[0] != '#' && sscanf(line, "%lf,%lf,%lf", &x, &y, &z) == 3) {
      k++;
      if (z < z_lo) z_lo = z, lowest = k;
      if (z > z_hi) z_hi = z, highest = k;
    }
  fclose(f);
  snprintf(far_row, sizeof far_row, "%d,%d,0,0,0\n", lowest, highest);
  char far_says[64];
  snprintf(far_says, sizeof far_says, ":2: grains %d and %d do not touch", lowest, highest);
  const struct {
    const char *rows, *says;
  } bad[] = {
      {"1,2,3\n", ":2: expected a,b,sx,sy,sz"},
      {"1,2,0,0,x\n", ":2: expected a,b,sx,sy,sz"},
      {"0,2,0,0,0\n", ":2: grain 0: the pile has grains 1 .. 300"},
      {"1,301,0,0,0\n", ":2: grain 301"},
      {"1,lid,0,0,0\n", ":2: no wall 'lid' in the scene"},
      {"1,ball,0,0,0\n", "does not touch the wall 'ball' (not there at the start)"},
      {"1,1,0,0,0\n", ":2: grain 1"},
      {far_row, far_says},
  };
  char file[400], hist_set[500], rows[512], path[400];
  snprintf(file, sizeof file, "init.file=%s/release.csv", prep);
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    snprintf(rows, sizeof rows, "# a bad history\n%s", bad[k].rows);
    char name[32];
    snprintf(name, sizeof name, "bad-%zu.csv", k);
    th_write_file(path, (int)sizeof path, name, rows);
    snprintf(hist_set, sizeof hist_set, "init.history=%s", path);
    snprintf(out, sizeof out, "%s/run-%zu", dir, k);
    const char *sets[] = {"process.start=release", "init.mode=file", file, hist_set, NULL};
    cr_expect_eq(run(out, sets, msg, sizeof msg), 2, "%s: exit 2 expected (%s)", bad[k].rows, msg);
    cr_expect(strstr(msg, bad[k].says) != NULL, "%s: the message should say '%s': %s", bad[k].rows,
              bad[k].says, msg);
  }
  /* a contact given twice */
  snprintf(rows, sizeof rows, "%s%s", first, first);
  th_write_file(path, (int)sizeof path, "twice.csv", rows);
  snprintf(hist_set, sizeof hist_set, "init.history=%s", path);
  snprintf(out, sizeof out, "%s/run-twice", dir);
  const char *sets[] = {"process.start=release", "init.mode=file", file, hist_set, NULL};
  cr_expect_eq(run(out, sets, msg, sizeof msg), 2, "%s", msg);
  cr_expect(strstr(msg, ":2: this contact was given before") != NULL, "%s", msg);
  /* without a file to belong to */
  const char *lattice[] = {hist_set, NULL};
  snprintf(out, sizeof out, "%s/run-lattice", dir);
  cr_expect_eq(run(out, lattice, msg, sizeof msg), 2, "%s", msg);
  cr_expect(strstr(msg, "init.history needs init.mode = file") != NULL, "%s", msg);
}

/* output.stage_piles: the pile at the end of each stage of the preparation, each with its springs,
 * and each a pile a run can start from. */
Test(history, each_stage_leaves_its_pile_and_springs_a_run_can_start_from) {
  char dir[] = "/tmp/jetsim-history-XXXXXX", prep[300], msg[8192];
  cr_assert_not_null(mkdtemp(dir));
  snprintf(prep, sizeof prep, "%s/prep", dir);
  const char *prep_sets[] = {"output.stage_piles=on", "jet.time=1e-4", NULL};
  cr_assert_eq(run(prep, prep_sets, msg, sizeof msg), 0, "%s", msg);
  static const char *const stage[] = {"settle", "press", "hold", "fall"};
  for (int s = 0; s < 4; s++) {
    char csv[400], hist[400], data[400], line[512], file_set[500], hist_set[500], out[400];
    snprintf(csv, sizeof csv, "%s/%s.csv", prep, stage[s]);
    snprintf(hist, sizeof hist, "%s/%s-history.csv", prep, stage[s]);
    snprintf(data, sizeof data, "%s/%s.data", prep, stage[s]);
    cr_expect_eq(access(data, R_OK), 0, "%s: missing", data);
    FILE *f = fopen(csv, "r");
    cr_assert_not_null(f, "%s: missing", csv);
    int grains = 0, rows = 0;
    while (fgets(line, sizeof line, f)) grains += line[0] != '#';
    fclose(f);
    f = fopen(hist, "r");
    cr_assert_not_null(f, "%s: missing", hist);
    while (fgets(line, sizeof line, f)) rows += line[0] != '#';
    fclose(f);
    cr_expect_eq(grains, 300, "%s: %d grains", csv, grains);
    cr_expect(rows > 300, "%s: a settled pile of 300 grains has more contacts than grains: %d", hist, rows);
    snprintf(file_set, sizeof file_set, "init.file=%s", csv);
    snprintf(hist_set, sizeof hist_set, "init.history=%s", hist);
    snprintf(out, sizeof out, "%s/from-%s", dir, stage[s]);
    const char *sets[] = {
        "process.start=release", "init.mode=file", file_set, hist_set, "jet.time=1e-4", NULL};
    cr_expect_eq(run(out, sets, msg, sizeof msg), 0, "a run from the %s pile: %s", stage[s], msg);
  }
}
