# rat.gp — the rat mesentery (data/rat-mesentery-netflow.dat, 1130
# segments) solved with NetFlowV2's settings: every segment's discharge
# hematocrit against its diameter.
W = 900; H = 560
load "doc/figures/setup.gnuplot"
set title "Rat mesentery, 1130 segments: discharge hematocrit per segment"
set xlabel "segment diameter D (µm)"
set ylabel "H_d"
set logscale x
set xrange [2:100]
set yrange [0:*]
set key top right
rat = "hct-network file data/rat-mesentery-netflow.dat -q --law vivo1994 " . \
      "--plasma-viscosity 1.0466 --mcv 55 --phase-separation pries2005"
plot tool(rat) using 4:7 with points pt 7 ps 0.5 notitle
