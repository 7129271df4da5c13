/* Prints the results table of results/schema.sql as engine/result_table.c defines it: a comment
 * naming each column's run.h5 attribute and unit, then the CREATE TABLE (no comment inside it:
 * SQLite's DROP COLUMN, which the tests use to make older files, breaks on one between two
 * columns). tests/check-schema.sh compares it with the file. */
#include <stdio.h>
#include <string.h>

#include "result_table.h"

int main(void) {
  size_t n;
  const js_result_field *f = js_result_fields(&n);
  printf("-- One row per done run; its columns are the rows of engine/result_table.c, in their order\n"
         "-- (this block is generated: tests/check-schema.sh --update). Each column, the run.h5\n"
         "-- attribute it is read from and its unit (D: grain diameters; W: the pile's weight):\n");
  for (size_t k = 0; k < n; k++)
    printf("--   %-26s %s%s%s%s\n", f[k].column, strcmp(f[k].attr, f[k].column) ? "from " : "",
           strcmp(f[k].attr, f[k].column) ? f[k].attr : "", strcmp(f[k].attr, f[k].column) ? ", " : "",
           f[k].unit);
  printf("CREATE TABLE results (\n  run_id TEXT PRIMARY KEY REFERENCES runs(id)");
  for (size_t k = 0; k < n; k++) printf(",\n  %s %s", f[k].column, js_result_sql_type(f[k].type));
  printf("\n);\n");
  return 0;
}
