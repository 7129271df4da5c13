#!/usr/bin/env bash
# make demo: the engine on its default scene: derived quantities, a run, and what run.h5 holds.
# (The sweep runner, jetsweep, and its quick study come with a later issue.)
set -euo pipefail
jetsim=${1:-bin/jetsim}
scene=studies/scenes/tube-packing.scene
out=results/demo
echo "== jetsim info $scene"
"$jetsim" info "$scene"
echo "== jetsim run $scene --out $out --threads 2"
rm -rf "$out"
"$jetsim" run "$scene" --out "$out" --threads 2
echo "== $out/run.h5: time series (t, kinetic energy, contacts, max overlap / R), every 10th sample"
h5dump -d /series/t -d /series/e_kin -d /series/n_contacts -d /series/max_overlap -y -w 0 "$out/run.h5" \
  | awk '/DATA \{/{getline; print}' | tr -s ' ' | cut -c1-200
