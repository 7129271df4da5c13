#!/usr/bin/env bash
# The results table in results/schema.sql is what engine/result_table.c defines (printed by
# build/results_schema), generated, never edited by hand: this fails when they differ.
# `tests/check-schema.sh --update` rewrites the block between its two marker lines.
set -euo pipefail
cd "$(dirname "$0")/.."
printer=${BUILD:-build}/results_schema
doc=results/schema.sql
begin='-- BEGIN results (generated from engine/result_table.c)'
end='-- END results'
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$printer" > "$tmp/table"
awk -v b="$begin" -v e="$end" '$0 == e {f = 0} f {print} $0 == b {f = 1}' "$doc" > "$tmp/doc"
if [ "${1:-}" = --update ]; then
  awk -v b="$begin" -v e="$end" -v t="$tmp/table" '
    $0 == b {print; while ((getline line < t) > 0) print line; f = 1; next}
    $0 == e {f = 0}
    !f {print}' "$doc" > "$tmp/new.sql"
  cp "$tmp/new.sql" "$doc"
  echo "check-schema: $doc rewritten from engine/result_table.c"
  exit 0
fi
grep -qx -- "$begin" "$doc" && grep -qx -- "$end" "$doc" ||
  { echo "check-schema: $doc lacks the marker lines of the results table" >&2; exit 1; }
if ! diff -u "$tmp/doc" "$tmp/table" > "$tmp/diff"; then
  echo "check-schema: the results table of $doc is not engine/result_table.c's (run tests/check-schema.sh --update):" >&2
  cat "$tmp/diff" >&2
  exit 1
fi
echo "check-schema: ok ($(grep -c '^  [a-z_]* [A-Z]*,\?$' "$tmp/table") columns)"
