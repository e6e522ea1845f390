# crossing.gp — the optimal tube hematocrit H_o(D) and the tube hematocrit
# that a systemic (reservoir) hematocrit H_r = 0.45 gives, against the
# diameter; where they cross, the systemic hematocrit is optimal.
W = 1000; H = 420
load "doc/figures/setup.gnuplot"
set multiplot layout 1,2 title "Optimal and actual tube hematocrit at H_r = 0.45"
set logscale x
set xrange [5:1000]
set yrange [0.2:0.8]
set xlabel "D (µm)"
set ylabel "tube hematocrit"
set key top right
opt(t, law) = t . " -q --optimum --reservoir 0.45 " . law . " -d 5:1000:200:log"
cross(t, law) = t . " -q --crossing 0.45 " . law . " -d 5:1000:200:log"
set title "two-fluid model, tube"
plot tool(opt("hct-twofluid", "")) using 1:2 title "optimum H_o", \
     tool(opt("hct-twofluid", "")) using 1:7 title "H_t at H_r = 0.45", \
     tool(cross("hct-twofluid", "")) using 1:2:(sprintf("D* = %.1f µm", $1)) \
	with labels point pt 7 ps 1.5 offset 0,-1.5 left notitle
set title "Pries in vitro (1992)"
plot tool(opt("hct-pries", "--law vitro")) using 1:2 title "optimum H_o", \
     tool(opt("hct-pries", "--law vitro")) using 1:7 title "H_t at H_r = 0.45", \
     tool(cross("hct-pries", "--law vitro")) using 1:2:(sprintf("D* = %.1f µm", $1)) \
	with labels point pt 7 ps 1.5 offset 0,-1.5 left notitle
unset multiplot
