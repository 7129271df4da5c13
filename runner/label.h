#pragma once
/* How a scene key is named for a reader: with its unit from the engine's key table. */

#include <stddef.h>

/* "grain.density (kg/m^3)"; a key without a unit (unit 1 or -) or unknown to the engine, as it
 * is: "grain.friction". */
void sw_key_label(const char *key, char *out, size_t len);
