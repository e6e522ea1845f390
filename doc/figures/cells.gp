# cells.gp — the 2D study's series at W = 40 um (data/study, made by
# models/study.sh): the red-cell flux, the discharge hematocrit and the
# cell-free layer of the hct-lbm runs against H_t, with their error bars,
# and the slit two-fluid model fitted to them by hct-calibrate.
W = 1000; H = 420
load "doc/figures/setup.gnuplot"
if (!exists("runs")) runs = "data/study/w40_ca0.9.tsv"
if (!exists("params")) params = "data/study/w40_ca0.9.params"
# the width as simulated, in um: W/R lattice units times R = 2.7 um
stats runs using ($1 / $16 * 2.7) nooutput
wum = sprintf("%.6g", STATS_mean)
# the model up to H_t = 0.62 or just below its packing H_m
hm = real(system("awk '$1 == \"hmax\" { print $3 }' " . params))
top = sprintf("%.6g", (hm < 0.625 ? 0.99 * hm : 0.62))
model = tool("hct-twofluid -q -g slit -p " . params . " -d " . wum . " -t 0.01:" . top . ":61")
set multiplot layout 1,3
set xrange [0:0.65]
set xlabel "H_t"
set key top left
set title "red-cell flux, W = " . wum . " µm, Ca 0.9"
set ylabel "Q_{RBC}/Q_0"
plot runs using 15:($21/$10):($22/$10) with yerrorbars pt 7 title "hct-lbm", \
     model using 2:6 title "two-fluid fit"
set title "discharge hematocrit"
set ylabel "H_r"
plot runs using 15:23:24 with yerrorbars pt 7 title "hct-lbm", \
     model using 2:7 title "two-fluid fit", x lc rgb "#999999" dt 2 title "H_r = H_t"
set title "cell-free layer (each wall)"
set ylabel "e/R"
set key top right
plot runs using 15:($25/$16):($26/$16) with yerrorbars pt 7 title "hct-lbm", \
     model using 2:($4 / 2.7) title "two-fluid fit"
unset multiplot
