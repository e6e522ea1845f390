# 55-cells.sh — what the red cells of hct-lbm cost beside the fluid step
# at the case: H_t = 0.45, R = 6, W = 14.8 R = 89 (32 cells on
# 89 x 89), each kernel on one thread, the 4-point kernel on two threads
# and in a channel four times as long (356 x 89, 128 cells).  mlups_ratio
# is the coupled step's MLUPS over the fluid step's on the same lattice;
# the columns after it say where the cells' time goes (bench_cells.c:
# repulsion_us is the forces beyond the membranes: the pair list, the
# walls and the guards).  Run by `make bench` with HCT_BENCH set; about a
# minute.
set -u
B=${HCT_BENCH:+$HCT_BENCH/}bench_cells
"$B" 0 4 || exit 1
"$B" 0 3 | grep -v '^#' || exit 1
"$B" 0 2 | grep -v '^#' || exit 1
"$B" 0 4 200 7 1 356 | grep -v '^#' || exit 1
"$B" 0 4 500 7 2 | grep -v '^#' || exit 1
