#!/usr/bin/env bash
# make demo: the paper's whole process on the quick scene (fill, settle, press, hold,
# release, jet), its early jet velocity, and pictures of the jet.
# (The sweep runner, jetsweep, and its quick study come with a later issue.)
set -euo pipefail
bin=${1:-bin}
scene=studies/scenes/quick.scene
out=results/demo
echo "== jetsim info $scene (derived quantities)"
"$bin/jetsim" info "$scene" | grep -E "kn_pp|m_star_pp|omega_n|t_contact |dt |n_grains"
echo "== jetsim run $scene --out $out --threads 2 --set jet.snapshot_interval=5e-4"
rm -rf "$out"
"$bin/jetsim" run "$scene" --out "$out" --threads 2 --set jet.snapshot_interval=5e-4
echo "== the jet in $out/run.h5"
for a in v_jet_early t_v_jet_early v0 ball_load_release pile_weight overlap_max_release wall_seconds; do
  printf '%-22s %s\n' "$a" "$(h5dump -a "/$a" "$out/run.h5" | awk '/\(0\)/{sub(/.*\(0\): */, ""); print}')"
done
echo "== pictures"
"$bin/jetplot" "$out"
