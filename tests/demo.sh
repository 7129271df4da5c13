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
echo "== what $out/run.h5 holds"
h5ls -r "$out/run.h5"
for a in kn_pp t_contact dt n_grains steps t_end wall_seconds status; do
  printf '%-14s %s\n' "$a" "$(h5dump -a "/$a" "$out/run.h5" | awk '/\(0\)/{sub(/.*\(0\): */, ""); print}')"
done
