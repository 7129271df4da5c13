set terminal pngcairo size 1440,800 font ',10'
set output 'results/figures/fig3.png'
set multiplot layout 2,3
set grid
set ylabel 'early V_{jet} (m/s)'
set yrange [0:*]
set key bottom right
set offsets graph 0.05, graph 0.05, 0, 0
set title "(a) fig3a-friction\n5 points, 15 runs done, 0 without a jet" noenhanced
set xlabel 'grain.friction' noenhanced
unset logscale x
set xrange [*:*]
plot 'results/figures/fig3-a.dat' using 1:2:3 with yerrorlines pt 7 title 'mean, 95% CI of the seeds'
set title "(b) fig3b-restitution\n5 points, 15 runs done, 0 without a jet" noenhanced
set xlabel 'grain.restitution' noenhanced
unset logscale x
set xrange [*:*]
plot 'results/figures/fig3-b.dat' using 1:2:3 with yerrorlines pt 7 title 'mean, 95% CI of the seeds'
set title "(c) fig3c-cohesion\n5 points, 15 runs done, 0 without a jet" noenhanced
set xlabel 'grain.cohesion' noenhanced
unset logscale x
set xrange [*:*]
plot 'results/figures/fig3-c.dat' using 1:2:3 with yerrorlines pt 7 title 'mean, 95% CI of the seeds'
set title "(d) fig3e-density\n5 points, 15 runs done, 0 without a jet" noenhanced
set xlabel 'grain.density' noenhanced
unset logscale x
set xrange [*:*]
plot 'results/figures/fig3-d.dat' using 1:2:3 with yerrorlines pt 7 title 'mean, 95% CI of the seeds'
set title "(e) young\n5 points, 15 runs done, 0 without a jet" noenhanced
set xlabel 'grain.youngs_modulus' noenhanced
set logscale x
set xrange [*:*]
plot 'results/figures/fig3-e.dat' using 1:2:3 with yerrorlines pt 7 title 'mean, 95% CI of the seeds'
set title "(f) V_jet against sqrt(k_n/m*)\nlines: beta fitted through the origin to every run" noenhanced
set xlabel 'sqrt(k_n/m*) (1/s)'
unset logscale x
set format x '%.0s%c'
set xrange [0:*]
set offsets 0, graph 0.05, 0, 0
set key noenhanced at graph 0.03, graph 0.97 left top Left reverse
plot 'results/figures/fig3-a.dat' using 4:2:3 with yerrorbars pt 5 title 'fig3a-friction', 'results/figures/fig3-b.dat' using 4:2:3 with yerrorbars pt 7 title 'fig3b-restitution', 'results/figures/fig3-c.dat' using 4:2:3 with yerrorbars pt 9 title 'fig3c-cohesion', 'results/figures/fig3-d.dat' using 4:2:3 with yerrorbars pt 11 title 'fig3e-density', 'results/figures/fig3-e.dat' using 4:2:3 with yerrorbars pt 5 title 'young', 3.13488707e-06*x title 'fig3e-density: beta = 3.13 ± 0.22 µm, R² = 0.867', 3.06220984e-06*x title 'young: beta = 3.06 ± 0.14 µm, R² = 0.956'
unset multiplot
