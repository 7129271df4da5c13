#pragma once
/* CSV fields by RFC 4180: a text field is quoted when it holds a comma, a quote, a CR or a LF,
 * a quote inside it doubled; a number is written in its shortest form that reads back to the
 * same double (the database's value, bit for bit). */

#include <stdio.h>

/* Writes text as one field (NULL is an empty field). */
void sw_csv_text(FILE *out, const char *text);

/* Writes v as one field; NaN (SQL NULL) is an empty field. */
void sw_csv_number(FILE *out, double v);

/* v in the fewest significant digits (1..17) that strtod reads back to v, into out. */
void sw_shortest_double(double v, char out[32]);
