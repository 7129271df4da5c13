/* The order in which jetsweep lists a study's points: by their overrides, key by key, a value
 * that is a number compared as a number (rho = 500 before 2500, E = 5e7 before 1e9), any other
 * value as text. */
#ifndef SW_ORDER_H
#define SW_ORDER_H

#include <stddef.h>

/* Compares two canonical points ("key=value" lines, keys sorted; study.h) of la and lb bytes
 * (neither need end in '\0'): < 0, 0 or > 0, as strcmp. */
int sw_point_order(const char *a, size_t la, const char *b, size_t lb);

#endif
