#!/bin/sh
# A misbehaving engine for tests/test_runner.c, chosen by the point's run.time (unused by process
# scenes): 1 crashes (SIGSEGV), 2 hangs, 3 exits 3, 4 leaves a truncated run.h5 and exits 0,
# 6 crashes on its first attempt only (a mark in its run directory) and then runs as below;
# anything else runs the real engine ($JETSIM_REAL) for a moment on a small plain scene, which
# leaves a complete run.h5 (with no jet, so its V_jet stays NULL) in a fraction of a second.
out=""
mode=0
prev=""
for a in "$@"; do
  case "$prev" in --out|--resume) out=$a ;; esac
  case "$a" in run.time=1) mode=1 ;; run.time=2) mode=2 ;; run.time=3) mode=3 ;; run.time=4) mode=4 ;;
    run.time=6) mode=6 ;; esac
  prev=$a
done
case $mode in
  1) kill -SEGV $$ ;;
  2) exec sleep 1000 ;;
  3) echo "jetsim: error: step 12 (t = 1e-6 s): grain 7 overlaps by 0.3 of its radius" >&2; exit 3 ;;
  4) printf 'HDF\r\n' > "$out/run.h5"; exit 0 ;;
  6) [ -e "$out/crashed-once" ] || { : > "$out/crashed-once"; kill -SEGV $$; } ;;
esac
exec "$JETSIM_REAL" run studies/scenes/tube-packing.scene --set run.time=1e-4 --set output.series_interval=1e-5 \
  --out "$out" --quiet
