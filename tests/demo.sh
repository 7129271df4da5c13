#!/usr/bin/env bash
# make demo: the quick study (three densities on the quick scene, the paper's whole process
# each) through jetsweep: results, the beta fit, and pictures of one jet.
set -euo pipefail
bin=${1:-bin}
db=results/demo.db
rm -f "$db" "$db"-wal "$db"-shm
rm -rf results/quick
echo "== jetsweep plan studies/quick.study"
"$bin/jetsweep" plan studies/quick.study --db "$db"
echo "== jetsweep run studies/quick.study -j 2"
"$bin/jetsweep" run studies/quick.study -j 2 --db "$db"
echo "== jetsweep results quick"
"$bin/jetsweep" results quick --db "$db"
echo "== jetsweep status"
"$bin/jetsweep" status --db "$db"
echo "== jetsweep plot quick (V_jet against rho, and against sqrt(k_n/m*) with beta)"
"$bin/jetsweep" plot quick --db "$db" --plots results/demo-plots
echo "== pictures of the rho = 2500 jet (jetsim run with snapshots, then jetplot)"
out=results/demo
rm -rf "$out"
"$bin/jetsim" run studies/scenes/quick.scene --out "$out" --threads 2 --quiet --set jet.snapshot_interval=5e-4
"$bin/jetplot" "$out"
