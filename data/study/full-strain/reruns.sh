#!/bin/bash
# reruns.sh < LIST > COMMANDS — the resolution study's runs that the 2 %
# stop ended early (LIST: "TABLE H_t" lines, TABLE under data/study), made
# again at the full strain: each from the table's own sweep line with the
# one H_t, on models/study.scene, whose min_strain = 250 keeps the stop
# from ending it.  The same scene without min_strain must have the scene
# hash the table gives its run (the scene is the one the table ran), else
# the line is refused.  Writes each run's scene under OUT/runs/NAME and
# prints its command.  Run from the top of the tree, hct-lbm in B.
set -eu
B=${B:-build/bin} S=models/study.scene D=data/study O=${OUT:-reruns}
grep -v '^min_strain' $S >$O/base-nomin.scene
while read -r f ht; do
	sw=$(grep '^# sweep: ' "$D/$f" | sed 's/^# sweep: //; s/-s cells.ht=[^ ]*//')
	name=$(echo "$f" | tr / _ | sed 's/\.tsv$//')_$ht
	idx=$(awk -v h="$ht" '/^# W L / { for (i = 2; i <= NF; i++) if ($i == "cells_ht") c = i - 1; next }
		!/^#/ && NF { if (c && $c + 0 == h + 0) print n + 0; n++ }' "$D/$f")
	want=$(grep "^# run $idx: " "$D/$f" | sed 's/.*sha256 = //')
	eval "\"$B/hct-lbm\" --sweep $O/base-nomin.scene $sw -s cells.ht=$ht -o $O/chk/$name" >/dev/null
	got=$("$B/hct-lbm" --canonical "$O/chk/$name/run/scene" | sha256sum | cut -d' ' -f1)
	[ "$got" = "$want" ] || { echo "$name: scene sha256 $got, the table's $want" >&2; continue; }
	eval "\"$B/hct-lbm\" --sweep $S $sw -s cells.ht=$ht -o $O/runs/$name" >/dev/null
	echo "$B/hct-lbm --resume -o $O/runs/$name/run $O/runs/$name/run/scene"
done
