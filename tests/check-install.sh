#!/usr/bin/env bash
# make install into a scratch PREFIX, then, from another directory, the installed programs plan an
# installed study and read its scene: an installed user has something to start from.
set -euo pipefail
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
make -s install PREFIX="$tmp/prefix" > /dev/null
share="$tmp/prefix/share/jetsim/studies"
cd "$tmp"
"$tmp/prefix/bin/jetsim" info "$share/scenes/quick.scene" | grep '^kn_pp ' > /dev/null ||
  { echo "check-install: the installed jetsim does not read the installed quick scene" >&2; exit 1; }
"$tmp/prefix/bin/jetsweep" plan "$share/quick.study" --db "$tmp/plan.db" | grep '9 points on .*share/jetsim/studies/scenes/quick.scene' > /dev/null ||
  { echo "check-install: the installed jetsweep does not plan the installed quick study" >&2; exit 1; }
for page in jetsim jetsweep; do
  [ -s "$tmp/prefix/share/man/man1/$page.1" ] || { echo "check-install: no $page.1" >&2; exit 1; }
done
echo "check-install: ok"
