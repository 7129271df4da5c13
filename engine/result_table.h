#pragma once
/* The results a run leaves in run.h5 that jetsweep keeps in its database: for each, the root
 * attribute the engine writes, the column of the results table (results/schema.sql) jetsweep
 * ingests it into, its unit (written to run.h5's /units group) and its type. One row here and
 * the quantity's computation are all a new result takes: the engine writes it with
 * js_output_result, jetsweep reads it by this table, and a test compares the table with the
 * schema. */

#include <stdbool.h>
#include <stddef.h>

typedef enum {
  JS_RESULT_REAL,    /* a double attribute; NaN (no such value in this run) is NULL */
  JS_RESULT_INTEGER, /* a number the database keeps as an integer */
  JS_RESULT_TEXT     /* a string attribute (a stage's end reason as a word) */
} js_result_type;

typedef struct {
  const char *attr;   /* run.h5 root attribute */
  const char *column; /* column of the database's results table */
  const char *unit;   /* its /units entry (for text: what the words are) */
  js_result_type type;
  bool process_only; /* written by the process only: a plain run has none of them (NULL) */
} js_result_field;

/* The table, n rows. */
const js_result_field *js_result_fields(size_t *n);

/* The SQL type of a column of this type: REAL, INTEGER or TEXT. */
const char *js_result_sql_type(js_result_type type);

/* The row of a run.h5 attribute, or NULL when the database does not keep it. */
const js_result_field *js_result_field_find(const char *attr);
