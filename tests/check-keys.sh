#!/usr/bin/env bash
# The key table in doc/keys.md is what `jetsim keys` prints, generated, never edited by hand:
# this fails when they differ. `tests/check-keys.sh --update` rewrites it.
set -euo pipefail
cd "$(dirname "$0")/.."
jetsim=${1:-bin/jetsim}
[ "$jetsim" = --update ] && jetsim=bin/jetsim
doc=doc/keys.md
heading='# Scene keys (`jetsim keys`)'
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$jetsim" keys > "$tmp/keys"
# the block between the first two fence lines after the heading
awk -v h="$heading" '$0 == h {f = 1; next} f && /^```$/ {c++; if (c == 2) exit; next} f && c == 1' "$doc" > "$tmp/doc"
if [ "${1:-}" = --update ]; then
  awk -v h="$heading" -v keys="$tmp/keys" '
    $0 == h {print; f = 1; next}
    f && /^```$/ {c++; print; if (c == 1) while ((getline line < keys) > 0) print line; if (c == 2) f = 0; next}
    f && c == 1 {next}
    {print}' "$doc" > "$tmp/new.md"
  cp "$tmp/new.md" "$doc"
  echo "check-keys: $doc rewritten from jetsim keys"
  exit 0
fi
if ! diff -u "$tmp/doc" "$tmp/keys" > "$tmp/diff"; then
  echo "check-keys: $doc is not what jetsim keys prints (run tests/check-keys.sh --update):" >&2
  cat "$tmp/diff" >&2
  exit 1
fi
echo "check-keys: ok"
