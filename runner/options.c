/* jetsweep's option parsing (options.h). */
#include "options.h"

#include <getopt.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int sw_usage_error(const char *msg, const char *arg) {
  fprintf(stderr, "jetsweep: error: %s%s%s (see jetsweep --help)\n", msg, arg ? ": " : "", arg ? arg : "");
  return 2;
}

/* An integer in [lo, hi], the whole text: read as a long and checked before it becomes an int
 * (a cast first would read 4294967297 as 1). */
static int parse_int(const char *text, long lo, long hi, int *out) {
  char *end;
  long v = strtol(text, &end, 10);
  if (end == text || *end || v < lo || v > hi) return 0;
  *out = (int)v;
  return 1;
}

static int parse_seconds(const char *text, double *out) {
  char *end;
  double v = strtod(text, &end);
  if (end == text || *end) return 0;
  *out = v;
  return 1;
}

enum {
  OPT_DB = 256,
  OPT_OUT,
  OPT_JETSIM,
  OPT_CSV,
  OPT_PLOTS,
  OPT_THREADS,
  OPT_RETRIES,
  OPT_TIMEOUT,
  OPT_BACKEND,
  OPT_PARTITION,
  OPT_TIME,
  OPT_DETACH,
  OPT_CPUS,
  OPT_MAX_PARALLEL,
  OPT_POLL
};

/* The option that getopt_long stopped at, for the message: argv[optind - 1] or the short one. */
static const char *offending(char **argv, int argc) {
  return optind - 1 < argc && optind >= 1 ? argv[optind - 1] : "?";
}

/* Takes option c with its value v (getopt_long's) into a: 0, or the exit status of a usage error. */
static int take_option(int c, const char *v, sw_args *a, int csv_file, int argc, char **argv) {
  switch (c) {
  case 1:
    if (a->study) return sw_usage_error("unexpected argument", v);
    a->study = v;
    break;
  case OPT_DB:
    a->db = v;
    break;
  case OPT_OUT:
    a->out = v;
    break;
  case OPT_JETSIM:
    a->jetsim = v;
    break;
  case OPT_CSV:
    a->csv = 1;
    if (csv_file) a->csv_file = v;
    break;
  case OPT_PLOTS:
    a->plots = v;
    break;
  case 'j':
    if (!parse_int(v, 1, 64, &a->jobs)) return sw_usage_error("-j must be 1..64", v);
    break;
  case OPT_THREADS:
    if (!parse_int(v, 1, 1024, &a->threads)) return sw_usage_error("--threads must be 1..1024", v);
    break;
  case OPT_RETRIES:
    if (!parse_int(v, 0, 100, &a->retries)) return sw_usage_error("--retries must be 0..100", v);
    break;
  case OPT_TIMEOUT:
    if (!parse_seconds(v, &a->timeout) || !(a->timeout >= 0))
      return sw_usage_error("--timeout must be seconds >= 0", v);
    break;
  case OPT_BACKEND:
    if (strcmp(v, "local") && strcmp(v, "slurm"))
      return sw_usage_error("--backend must be local or slurm", v);
    a->slurm = !strcmp(v, "slurm");
    break;
  case OPT_PARTITION:
    a->partition = v;
    break;
  case OPT_TIME:
    a->time_limit = v;
    break;
  case OPT_DETACH:
    a->detach = 1;
    break;
  case OPT_CPUS:
    if (!parse_int(v, 1, 1024, &a->threads)) return sw_usage_error("--cpus-per-run must be 1..1024", v);
    break;
  case OPT_MAX_PARALLEL:
    if (!parse_int(v, 1, INT_MAX, &a->max_parallel)) return sw_usage_error("--max-parallel must be >= 1", v);
    break;
  case OPT_POLL:
    if (!parse_seconds(v, &a->poll) || !(a->poll > 0)) return sw_usage_error("--poll must be seconds > 0", v);
    break;
  case ':':
    return sw_usage_error("missing value", offending(argv, argc));
  default:
    return sw_usage_error("unknown option", offending(argv, argc));
  }
  return 0;
}

int sw_parse_options(int argc, char **argv, sw_args *a, int need_study, int csv_file) {
  *a = (sw_args){.db = "results/results.db", .out = "results", .jobs = 1, .threads = 1, .retries = 2};
  const struct option options[] = {{"db", required_argument, NULL, OPT_DB},
                                   {"out", required_argument, NULL, OPT_OUT},
                                   {"jetsim", required_argument, NULL, OPT_JETSIM},
                                   {"csv", csv_file ? required_argument : no_argument, NULL, OPT_CSV},
                                   {"plots", required_argument, NULL, OPT_PLOTS},
                                   {"jobs", required_argument, NULL, 'j'},
                                   {"threads", required_argument, NULL, OPT_THREADS},
                                   {"retries", required_argument, NULL, OPT_RETRIES},
                                   {"timeout", required_argument, NULL, OPT_TIMEOUT},
                                   {"backend", required_argument, NULL, OPT_BACKEND},
                                   {"partition", required_argument, NULL, OPT_PARTITION},
                                   {"time", required_argument, NULL, OPT_TIME},
                                   {"detach", no_argument, NULL, OPT_DETACH},
                                   {"cpus-per-run", required_argument, NULL, OPT_CPUS},
                                   {"max-parallel", required_argument, NULL, OPT_MAX_PARALLEL},
                                   {"poll", required_argument, NULL, OPT_POLL},
                                   {NULL, 0, NULL, 0}};
  optind = 0; /* GNU: start afresh (the tests parse several command lines in one process) */
  opterr = 0; /* the messages are ours */
  int c, rc = 0;
  /* "-" first: a positional argument comes back as option 1, in its place */
  while (rc == 0 && (c = getopt_long(argc, argv, "-:j:", options, NULL)) != -1)
    rc = take_option(c, optarg, a, csv_file, argc, argv);
  if (rc) return rc;
  if (need_study && !a->study) return sw_usage_error("missing STUDY", NULL);
  return 0;
}

int sw_parse_names(int argc, char **argv, sw_args *a, const char **first, const char **names, int max, int *n,
                   const char *too_many) {
  *a = (sw_args){.db = "results/results.db"};
  *n = 0;
  const struct option options[] = {{"db", required_argument, NULL, OPT_DB}, {NULL, 0, NULL, 0}};
  optind = 0;
  opterr = 0;
  int c;
  while ((c = getopt_long(argc, argv, "-:", options, NULL)) != -1) {
    if (c == OPT_DB)
      a->db = optarg;
    else if (c == ':')
      return sw_usage_error("missing value", offending(argv, argc));
    else if (c != 1)
      return sw_usage_error("unknown option", offending(argv, argc));
    else if (first && !*first)
      *first = optarg;
    else if (*n < max)
      names[(*n)++] = optarg;
    else
      return sw_usage_error(too_many, optarg);
  }
  return 0;
}
