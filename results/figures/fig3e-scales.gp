set terminal pngcairo size 1440,400 font ',10'
set output 'results/figures/fig3e-scales.png'
set multiplot layout 1,3
set grid
set ylabel 'early V_{jet} (m/s)'
set yrange [0:*]
set key bottom right
set offsets graph 0.05, graph 0.05, 0, 0
set title "(a) fig3e-density\n5 points, 15 runs done, 0 without a jet" noenhanced
set xlabel 'grain.density (kg/m^3)' noenhanced
unset logscale x
set xrange [*:*]
plot 'results/figures/fig3e-scales-a.dat' using 1:2:3 with yerrorbars lc 1 pt 5 title 'mean, 95% CI of the seeds'
set title "(b) fig3e-density-paper\n5 points, 10 runs done, 0 without a jet" noenhanced
set xlabel 'grain.density (kg/m^3)' noenhanced
unset logscale x
set xrange [*:*]
plot 'results/figures/fig3e-scales-b.dat' using 1:2:3 with yerrorbars lc 2 pt 7 title 'mean, 95% CI of the seeds'
set title "(c) V_jet against sqrt(k_n/m*)\nlines: beta fitted through the origin to every run" noenhanced
set xlabel 'sqrt(k_n/m*) (1/s)'
unset logscale x
set format x '%.0s%c'
set xrange [0:*]
set offsets 0, graph 0.05, 0, 0
set key noenhanced at graph 0.03, graph 0.97 left top Left reverse
plot 'results/figures/fig3e-scales-a.dat' using 4:2:3 with yerrorbars lc 1 pt 5 title 'fig3e-density', 'results/figures/fig3e-scales-b.dat' using 4:2:3 with yerrorbars lc 2 pt 7 title 'fig3e-density-paper', 3.13488707e-06*x lc 1 title 'fig3e-density: beta = 3.13 ± 0.22 µm, R² = 0.867', 3.32547775e-06*x lc 2 title 'fig3e-density-paper: beta = 3.33 ± 0.38 µm, R² = 0.728'
unset multiplot
