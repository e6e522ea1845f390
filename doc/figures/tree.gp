# tree.gp — the symmetric tree's optimal inflow hematocrit against the
# length exponent b (1000 -> 5 µm), for a = 1/3 (Murray) and 1/2, per law.
W = 900; H = 560
load "doc/figures/setup.gnuplot"
set title "Symmetric bifurcating tree, 1000 → 5 µm: optimal inflow hematocrit"
set xlabel "length exponent b   (L(i) = 2^{-b(i-1)} L(1))"
set ylabel "H_o"
set key top right
laws = "vitro vivo1994 vivo2005"
opt(a, law) = "hct-network -q --optimum -a " . a . " -b 0.17:1.4:50 --law " . law
colors = "#9400d3 #009e73 #0072b2"
plot for [i=1:3] tool(opt("0.3333333333333333", word(laws, i))) using 2:5 \
	lw 2 lc rgb word(colors, i) title word(laws, i) . ", a = 1/3", \
     for [i=1:3] tool(opt("0.5", word(laws, i))) using 2:5 \
	dt 2 lw 2 lc rgb word(colors, i) title word(laws, i) . ", a = 1/2"
