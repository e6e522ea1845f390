# flux.gp — red-cell flux against tube hematocrit at four diameters, for
# each law: the two-fluid model (tube) and the three Pries laws.
W = 1000; H = 760
load "doc/figures/setup.gnuplot"
set multiplot layout 2,2
set xrange [0:1]
set xlabel "H_t"
set ylabel "Q_{RBC}/Q_0"
set key tmargin center horizontal
diams = "8 15 40 200"
set title "two-fluid model, tube (e_0 = 2 µm)"
plot for [d in diams] tool("hct-twofluid -q -d ".d) using 2:6 title d." µm"
set title "Pries in vitro (1992)"
plot for [d in diams] tool("hct-pries -q -d ".d) using 2:5 title d." µm"
set title "Pries in vivo (1994)"
plot for [d in diams] tool("hct-pries -q --law vivo1994 -d ".d) using 2:5 title d." µm"
set title "Pries and Secomb in vivo with surface layer (2005)"
plot for [d in diams] tool("hct-pries -q --law vivo2005 -d ".d) using 2:5 title d." µm"
unset multiplot
