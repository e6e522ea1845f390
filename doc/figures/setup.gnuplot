# setup.gnuplot — loaded by every doc/figures/*.gp: the terminal and the
# common style.  The Makefile's `figures` target sets `bin` (the built
# tools) and `out` (the PNG to write); pngcairo when this gnuplot has it
# (gnuplot-nox may not), libgd's png otherwise.
if (!exists("bin")) bin = "build/bin"
if (!exists("out")) out = "figure.png"
if (!exists("W")) W = 900
if (!exists("H")) H = 600
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) {
	set terminal pngcairo size W,H font "sans,11" linewidth 1.5
} else {
	set terminal png size W,H font "sans,11" linewidth 1.5
}
set output out
set grid lc rgb "#dddddd"
set key top right noopaque
set style data lines
# every curve is one tool run, its rows read as they are (comment lines
# start with #); blank lines are dropped, so that a curve is one line
# however the tool separates the blocks of its table
tool(cmd) = "< " . bin . "/" . cmd . " | grep -v '^$'"
