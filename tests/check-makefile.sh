#!/usr/bin/env bash
# Checks the one thing that broke the first `make demo` on a fresh machine: the Makefile must
# not call pkg-config while make reads it (the packages are installed by the deps target, which
# runs later), and demo/test/bench/accuracy must run deps before anything is compiled.
set -euo pipefail
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/bin"
cat > "$tmp/bin/pkg-config" <<SHIM
#!/bin/sh
echo "pkg-config \$*" >> "$tmp/calls"
exit 1
SHIM
chmod +x "$tmp/bin/pkg-config"
fail=0
# 1. reading the Makefile (a target with no recipe that uses flags) calls no pkg-config
PATH="$tmp/bin:$PATH" make -s -n help BUILD="$tmp/build" BIN="$tmp/out" > /dev/null
if [ -s "$tmp/calls" ]; then
  echo "check-makefile: make calls pkg-config while reading the Makefile (use =, not :=):" >&2
  cat "$tmp/calls" >&2
  fail=1
fi
# 2. each target that installs packages runs deps before its first compiler line
for target in demo test bench accuracy; do
  out=$(make -n "$target" BUILD="$tmp/build" BIN="$tmp/out" 2>/dev/null | grep -n -m2 -E 'install-deps|^gcc ' || true)
  first=$(printf '%s\n' "$out" | head -1)
  case "$first" in
    *install-deps*) ;;
    *) echo "check-makefile: make $target compiles before it installs the packages: '$first'" >&2; fail=1 ;;
  esac
done
[ $fail -eq 0 ] && echo "check-makefile: ok"
exit $fail
