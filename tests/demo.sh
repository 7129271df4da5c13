#!/usr/bin/env bash
# make demo: the quick study (three densities, three seeds each, on the quick scene, the paper's
# whole process each) through jetsweep: results, the beta fit, and pictures of one of its jets.
set -euo pipefail
bin=${1:-bin}
db=results/demo.db
rm -f "$db" "$db"-wal "$db"-shm
rm -rf results/quick
echo "== jetsweep plan studies/quick.study --db $db"
"$bin/jetsweep" plan studies/quick.study --db "$db"
echo "== jetsweep run studies/quick.study -j 2 --db $db"
"$bin/jetsweep" run studies/quick.study -j 2 --db "$db"
echo "== jetsweep results quick --db $db"
"$bin/jetsweep" results quick --db "$db"
echo "== jetsweep status --db $db"
"$bin/jetsweep" status --db "$db"
echo "== jetsweep plot quick --db $db --plots results/demo-plots (V_jet against rho, and against sqrt(k_n/m*) with beta)"
"$bin/jetsweep" plot quick --db "$db" --plots results/demo-plots
echo "== pictures of the rho = 2500, seed 1 jet (its snapshots, drawn by jetplot)"
# the run directory is results/quick/<run id>; the id of that point comes from the database
# (RFC 4180: the overrides field has no comma or quote, so it is not quoted; its keys are sorted)
id=$("$bin/jetsweep" results quick --db "$db" --csv |
  awk -F, '$3 ~ /(^| )grain[.]density=2500( |$)/ && $3 ~ /(^| )init[.]seed=1( |$)/ { print $1 }')
[ -n "$id" ] || { echo "demo: no run of rho = 2500, seed 1 in $db" >&2; exit 1; }
rm -rf results/demo
cp -r "results/quick/$id" results/demo
"$bin/jetplot" results/demo
echo "== the demo's database is $db: name it in every query (the default is results/results.db),"
echo "   e.g. $bin/jetsweep fit quick --db $db"
