#include "label.h"

#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "jetsim.h"

void sw_key_label(const char *key, char *out, size_t len) {
  const js_key *k = js_key_find(key);
  bool has_unit = k && k->unit && strcmp(k->unit, "1") != 0 && strcmp(k->unit, "-") != 0;
  if (has_unit)
    snprintf(out, len, "%s (%s)", key, k->unit);
  else
    snprintf(out, len, "%s", key);
}
