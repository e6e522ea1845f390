# study.gp — the 2D study (data/study, made by models/study.sh; at R = 6
# its runs at their full strain, data/study/full-strain): the
# red-cell flux of the hct-lbm runs against H_t at each width (Ca 0.9),
# the optimum H_o against the width and against the capillary number
# (read off the simulated curves, and of the fitted slit two-fluid
# model; at R = 6, 8, 12, 16 and in the limit), the H_t that gives
# H_r = 0.45, the calibrated parameters against the width, and the flux
# and apparent viscosity against H_t at each capillary number
# (W = 20 um).  The errors of the fitted model
# (its parameters and its H_o) are the scaled ones of optima.tsv, times
# sqrt(chi2/dof): the model misses the runs by far more than their error
# bars, and the unscaled errors would be invisibly small.  The seed
# study's 2D values are drawn as open squares: H_o about 0.4 at 10 um
# and about 0.3 at 160 um (Ca 0.9), and at 20 um about 0.3 at Ca 0.09,
# rising to about 0.4 from Ca 1 to 90.  In red the optima of the
# series extrapolated to R -> infinity through three resolutions or more
# (those with n_R >= 3 in optima.tsv: extrapolated-R8-16/, through R = 8,
# 12, 16, where it has them, else resolution/extrapolated/, 20 um, Ca 0.9,
# and extrapolated/, through R = 6, 8, 12); those through two
# (R = 6 and 8) have errors of 0.01-0.09 per point and a model on its
# bound, and are not drawn; nor is a fitted model's H_o where its e0 is
# on the bound W/2.
W = 1100; H = 1200
load "doc/figures/setup.gnuplot"
# dir: the tables with every run at its full strain (R = 6 and the
# other resolutions, and the extrapolations); base: the study as run
# (resolution/R8/, which had no run to make again, is only there)
if (!exists("dir")) dir = "data/study/full-strain"
if (!exists("base")) base = "data/study"
opt = dir . "/optima.tsv"
# the scaled errors are its columns 21-24 (a table of an older study.sh
# has none: fit it again)
stats opt using 24 nooutput
if (!exists("STATS_records")) {
	exit error opt . ": no scaled errors (columns 21-24): run models/study.sh " . dir . " fit"
}
# the width series, narrowest first
files = system("ls " . dir . "/w*_ca0.9.tsv 2>/dev/null | sed 's,.*/w,,; s,_ca0.9.tsv,,' | sort -g")
# a table's rows by H_t (column 15): a sweep's runs are in the order
# they were asked for (80 um: 0.3, 0.4, 0.2, ...)
byht(f) = "< grep -v '^#' " . f . " | sort -g -k15,15"
wfile(w) = byht(dir . "/w" . w . "_ca0.9.tsv")
# the Ca series at 20 um, least deformable first
cas = system("ls " . dir . "/w20_ca*.tsv 2>/dev/null | sed 's,.*/w20_ca,,; s,.tsv,,' | sort -g")
cfile(ca) = byht(dir . "/w20_ca" . ca . ".tsv")
ok(x) = x > 0 ? x : NaN
# the extrapolated series' optima (none: no points); column 25 n_R, the
# fewest resolutions behind any point of a series; of a series in more
# than one table the first with n_R >= 3, the finest resolutions first
xopt = "< cat " . dir . "/extrapolated-R8-16/optima.tsv " . dir . "/resolution/extrapolated/optima.tsv " \
       . dir . "/extrapolated/optima.tsv 2>/dev/null | awk '!/^#/ && $25 >= 3 && !seen[$1]++'"
x3(v) = column(25) >= 3 ? v : NaN
# a fitted model with e0 on its bound W/2 (no core left: column 26
# e0_bound 1) has no H_o to show; a table without that column has none
core(v) = valid(26) ? (column(26) == 1 ? NaN : v) : v
# and the optima of the series made again at R = 8 (R8/, resolution/R8/)
r8 = "< cat " . dir . "/R8/optima.tsv " . base . "/resolution/R8/optima.tsv 2>/dev/null"
r12 = "< cat " . dir . "/R12/optima.tsv " . dir . "/resolution/R12/optima.tsv 2>/dev/null"
r16 = "< cat " . dir . "/R16/optima.tsv 2>/dev/null"
# at R = 12 and 16 the 5 points around the largest flux may have no
# maximum (Ca 90): there the 7-point optimum, drawn open
wide(v5, v7) = v5 > 0 ? NaN : ok(v7)
set multiplot layout 3,2
set xlabel "H_t"
set ylabel "Q_{RBC}/Q_0"
set title "red-cell flux, Ca 0.9"
set key top right
set xrange [0:0.65]
plot for [w in files] wfile(w) using 15:($21/$10):($22/$10) with yerrorlines pt 7 ps 0.7 \
     title w . " µm"
set title "red-cell flux, W = 20 µm"
plot for [ca in cas] cfile(ca) using 15:($21/$10):($22/$10) with yerrorlines pt 7 ps 0.7 \
     title "Ca " . ca
set logscale x
set xrange [7:200]
set yrange [0.15:0.8]
set xlabel "W (µm)"
set ylabel "H_t"
set title "optimum against width, Ca 0.9"
set key top left vertical samplen 1 font ",8" spacing 0.85
plot opt using 2:($3 == 0.9 ? ok($15) : NaN):16 with yerrorbars pt 7 title "H_o, simulated", \
     opt using ($2 * 1.04):($3 == 0.9 ? ok($19) : NaN):20 with yerrorbars pt 6 \
         title "H_o, simulated (wider window)", \
     opt using 2:($3 == 0.9 ? core(ok($13)) : NaN):24 with yerrorbars pt 9 title "H_o, fitted model", \
     opt using 2:($3 == 0.9 ? ok($18) : NaN) with points pt 13 title "H_t at H_r = 0.45", \
     r8 using ($2 * 1.08):($3 == 0.9 ? ok($15) : NaN):16 with yerrorbars pt 7 lc rgb "#e07000" \
         title "H_o, simulated, R = 8", \
     r12 using ($2 * 1.12):($3 == 0.9 ? ok($15) : NaN):16 with yerrorbars pt 7 lc rgb "#7a4a00" \
         title "H_o, simulated, R = 12", \
     xopt using ($2 * 0.96):($3 == 0.9 ? x3(ok($15)) : NaN):16 with yerrorbars pt 11 lc rgb "#aa0000" \
         title "H_o, simulated, R → ∞", \
     xopt using ($2 * 0.92):($3 == 0.9 ? x3(core(ok($13))) : NaN):24 with yerrorbars pt 5 lc rgb "#aa0000" \
         title "H_o, fitted model, R → ∞", \
     "-" using 1:2 with points pt 4 ps 1.5 lc rgb "#444444" title "seed study"
10 0.4
160 0.3
e
set xrange [0.05:150]
set xlabel "Ca"
set title "optimum against Ca, W = 20 µm"
plot opt using 3:($2 == 20 ? ok($15) : NaN):16 with yerrorbars pt 7 title "H_o, simulated", \
     opt using ($3 * 1.04):($2 == 20 ? ok($19) : NaN):20 with yerrorbars pt 6 \
         title "H_o, simulated (wider window)", \
     opt using 3:($2 == 20 ? core(ok($13)) : NaN):24 with yerrorbars pt 9 title "H_o, fitted model", \
     r8 using ($3 * 1.08):($2 == 20 ? ok($15) : NaN):16 with yerrorbars pt 7 lc rgb "#e07000" \
         title "H_o, simulated, R = 8", \
     r12 using ($3 * 1.12):($2 == 20 ? ok($15) : NaN):16 with yerrorbars pt 7 lc rgb "#7a4a00" \
         title "H_o, simulated, R = 12", \
     r12 using ($3 * 1.12):($2 == 20 ? wide($15, $19) : NaN):20 with yerrorbars pt 6 lc rgb "#7a4a00" \
         notitle, \
     r16 using ($3 * 1.16):($2 == 20 ? ok($15) : NaN):16 with yerrorbars pt 7 lc rgb "#3a2a00" \
         title "H_o, simulated, R = 16 (open: 7 points)", \
     r16 using ($3 * 1.16):($2 == 20 ? wide($15, $19) : NaN):20 with yerrorbars pt 6 lc rgb "#3a2a00" \
         notitle, \
     xopt using ($3 * 0.96):($2 == 20 ? x3(ok($15)) : NaN):16 with yerrorbars pt 11 lc rgb "#aa0000" \
         title "H_o, simulated, R → ∞", \
     xopt using ($3 * 0.92):($2 == 20 ? x3(core(ok($13))) : NaN):24 with yerrorbars pt 5 lc rgb "#aa0000" \
         title "H_o, fitted model, R → ∞", \
     "-" using 1:2 with points pt 4 ps 1.5 lc rgb "#444444" title "seed study"
0.09 0.3
1 0.4
90 0.4
e
set xrange [7:200]
set yrange [*:*]
set xlabel "W (µm)"
set ylabel "e_0 (µm), [η]"
set y2label "H_m"
set y2tics
set y2range [0.4:1.05]
set ytics nomirror
set yrange [0:*]
set title "calibrated two-fluid parameters, Ca 0.9 (errors × sqrt(χ^2/dof))"
set key default
set key top left
plot opt using 2:($3 == 0.9 ? $6 : NaN):21 with yerrorbars pt 7 title "e_0", \
     opt using 2:($3 == 0.9 ? $8 : NaN):22 with yerrorbars pt 5 title "[η]", \
     opt using 2:($3 == 0.9 ? $10 : NaN):23 axes x1y2 with yerrorbars pt 9 title "H_m"
unset logscale x
unset y2tics
unset y2label
set ytics mirror
set xrange [0:0.65]
set yrange [*:*]
set xlabel "H_t"
set ylabel "η_{app}"
set title "apparent viscosity, W = 20 µm"
plot for [ca in cas] cfile(ca) using 15:31:32 with yerrorlines pt 7 ps 0.7 title "Ca " . ca
unset multiplot
