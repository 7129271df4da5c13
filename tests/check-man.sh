#!/usr/bin/env bash
# The man pages (doc/jetsim.1, doc/jetsweep.1) name every option and command that the
# programs' --help prints: this fails when an option is added to a program and not to its page.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-bin}
status=0
for prog in jetsim jetsweep; do
  page=doc/$prog.1
  # the page as text: roff's \- is a hyphen
  text=$(sed -e 's/\\-/-/g' "$page")
  help=$("$bin/$prog" --help)
  # options (--name, -j) and the commands of the usage lines ("  prog CMD ...")
  words=$( { grep -oE -- '(^|[[ ])--?[a-z][a-z-]*' <<< "$help" | sed -E 's/^[[ ]//';
             grep -oE "^  $prog [a-z]+" <<< "$help" | awk '{print $2}'; } | sort -u)
  for w in $words; do
    if ! grep -qE -- "(^|[^a-z-])${w}([^a-z-]|$)" <<< "$text"; then
      echo "check-man: $page does not mention '$w' (from $prog --help)" >&2
      status=1
    fi
  done
done
# and each page is of the version the programs are
version=$("$bin/jetsim" --version | awk '{print $2}')
for prog in jetsim jetsweep; do
  if ! head -1 "doc/$prog.1" | grep -q "\"jetsim $version\""; then
    echo "check-man: doc/$prog.1 is not of jetsim $version (its .TH line: $(head -1 "doc/$prog.1"))" >&2
    status=1
  fi
done
[ $status -eq 0 ] && echo "check-man: ok"
exit $status
