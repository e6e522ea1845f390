# 55-cells.sh — what the red cells of hct-lbm cost beside the fluid step:
# 20 cells of R = 6 in an 89 x 89 channel, one thread, each kernel, and
# 40 cells (H_t = 0.57) with the default 4-point kernel.  Run by
# `make bench` with HCT_BENCH set; under a minute.
set -u
B=${HCT_BENCH:+$HCT_BENCH/}bench_cells
"$B" 20 4 || exit 1
"$B" 20 3 | grep -v '^#' || exit 1
"$B" 20 2 | grep -v '^#' || exit 1
"$B" 40 4 | grep -v '^#' || exit 1
