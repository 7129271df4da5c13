/* jetsweep's command-line options: getopt_long over one table, so `--db FILE`, `--db=FILE`, `-j 2`
 * and `-j2` all work, and every number is range-checked before it is narrowed. */
#ifndef SW_OPTIONS_H
#define SW_OPTIONS_H

typedef struct {
  const char *study, *db, *out, *jetsim, *csv_file, *plots;
  int jobs, threads, retries, csv;
  double timeout;
  const char *partition, *time_limit;
  int slurm, detach, max_parallel;
  double poll;
} sw_args;

/* One line on stderr, "jetsweep: error: MSG[: ARG] (see jetsweep --help)"; returns 2. */
int sw_usage_error(const char *msg, const char *arg);

/* The options of one command: argv[0] is the command's word (skipped), then options and at most
 * one positional STUDY, in any order. need_study: STUDY is required; csv_file: --csv takes a FILE
 * (export), else it is a flag (results). Returns 0, or 2 after a usage error. */
int sw_parse_options(int argc, char **argv, sw_args *a, int need_study, int csv_file);

/* The arguments of a command over several names (fit, figure): --db FILE and the names, the first
 * of them into *first when first is not NULL (figure's PNG); argv[0] is the command's word.
 * Returns 0, or 2 after a usage error (too_many names the limit of max names). */
int sw_parse_names(int argc, char **argv, sw_args *a, const char **first, const char **names, int max, int *n,
                   const char *too_many);

#endif
