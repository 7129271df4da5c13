#!/usr/bin/env bash
# The batched contact law's speed rests on the vectoriser (engine/batch.c, doc/benchmarks.md,
# "Contacts in batches"): each of its AVX-512 and AVX2 clones must hold packed square roots and
# divisions on zmm and ymm registers. This fails when a change to the law or the build leaves a
# clone scalar, which compiles and passes every test but runs at a fraction of the speed.
set -euo pipefail
cd "$(dirname "$0")/.."
obj=${1:-build/engine/batch.o}
status=0
# every clone: its name, then its instructions up to the next symbol
clones=$(objdump -d "$obj" | awk '/^[0-9a-f]+ <batch_[0-9]+\.(avx512f|avx2)>:/ {print substr($2, 2, length($2) - 3)}')
[ -n "$clones" ] || { echo "check-vector: no AVX-512 or AVX2 clone in $obj" >&2; exit 1; }
for c in $clones; do
  reg=zmm
  case $c in *avx2) reg=ymm ;; esac
  n=$(objdump -d "$obj" | awk -v s="<$c>:" '$2 == s {on = 1; next} /^[0-9a-f]+ </ {on = 0} on' |
      grep -cE "v(sqrt|div)pd[[:space:]]+.*%${reg}" || true)
  if [ "$n" -lt 2 ]; then
    echo "check-vector: $c holds $n packed vsqrtpd/vdivpd on $reg: not vectorised" >&2
    status=1
  fi
done
[ $status -eq 0 ] && echo "check-vector: ok ($(wc -w <<< "$clones") clones vectorised)"
exit $status
