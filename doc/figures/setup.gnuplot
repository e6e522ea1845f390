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
# every curve is one tool run whose table rows are read as they are:
# comment lines start with #, and blank lines between blocks are ignored
# because each run holds one block
tool(cmd) = "< " . bin . "/" . cmd
