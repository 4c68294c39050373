#!/usr/bin/env bash
# hsgsim cfd on the disc impeller end to end (coarse mesh, short run): every output with its
# columns; SIGINT writes a checkpoint and exits 130; --restart from it gives the same
# history.csv and flow.h5 fields as the run that was not interrupted; a bad restart is a
# clear error (exit 2); a numerical failure exits 3 with the last good state.
set -euo pipefail
HSGSIM=$1 CASE=$2 OUT=$3
rm -rf "$OUT" && mkdir -p "$OUT"
short=(--set cfd.mesh.cells_r=8 --set cfd.mesh.cells_z=16 --set 'cfd.transient.end="0.6 s"' --set cfd.transient.stop='"end"'
       --set cfd.transient.checkpoint_every=0 -q)
"$HSGSIM" cfd "$CASE" --out "$OUT/whole" "${short[@]}"
for f in flow.h5 flow.vtu flow_series.pvd history.csv fields.csv surface_velocity.csv checkpoint.h5; do
  [[ -s $OUT/whole/$f ]] || { echo "missing output $f"; exit 1; }
done
head -1 "$OUT/whole/history.csv" | grep -q '^time_s,dt_s,torque_N_m,' || { echo "history.csv columns: $(head -1 "$OUT/whole/history.csv")"; exit 1; }
# the solids volume over the vessel's, at every row: 0.58 x 15 mm / 150 mm of bed
awk -F, 'NR == 1 { for (k = 1; k <= NF; ++k) if ($k == "mean_alpha_s") c = k; next }
         { d = $c - 0.058; if (d < 0) d = -d; if (d > 1e-9) { print "mean_alpha_s " $c " in row " NR; exit 1 } }' "$OUT/whole/history.csv"
# the linear-solve counts: cumulative, a few BiCGSTAB iterations a step, no LU fallback here
awk -F, 'NR == 1 { for (k = 1; k <= NF; ++k) { if ($k == "linear_iterations") c = k; if ($k == "direct_solves") d = k }; next }
         { if ($c < last || $d != 0) { print "linear solves: " $c " iterations, " $d " fallbacks in row " NR; exit 1 }; last = $c }
         END { if (!(last > 0)) { print "no linear iterations counted"; exit 1 } }' "$OUT/whole/history.csv"
head -1 "$OUT/whole/surface_velocity.csv" | grep -q '^r_m,z_surface_m,alpha_s,u_theta_m_s' || { echo "surface_velocity.csv columns"; exit 1; }
grep -q 'DataSet timestep' "$OUT/whole/flow_series.pvd" || { echo "empty pvd series"; exit 1; }
# interrupted once the run is under way, then continued
"$HSGSIM" cfd "$CASE" --out "$OUT/cut" "${short[@]}" &
pid=$!
for _ in $(seq 1 200); do
  [[ -d $OUT/cut/snapshots ]] && [[ $(ls "$OUT/cut/snapshots" | wc -l) -ge 3 ]] && break
  sleep 0.05
done
kill -INT $pid
rc=0
wait $pid || rc=$?
if [[ $rc -eq 0 ]]; then echo "the run ended before the signal; inconclusive"; exit 1; fi
[[ $rc -eq 130 ]] || { echo "SIGINT gave exit code $rc, not 130"; exit 1; }
[[ -s $OUT/cut/checkpoint.h5 ]] || { echo "no checkpoint after SIGINT"; exit 1; }
[[ ! -e $OUT/cut/flow.h5 ]] || { echo "an interrupted run wrote flow.h5"; exit 1; }
"$HSGSIM" cfd "$CASE" --out "$OUT/cut" --restart "$OUT/cut" "${short[@]}"
cmp "$OUT/whole/history.csv" "$OUT/cut/history.csv" || { echo "the restarted history differs"; diff "$OUT/whole/history.csv" "$OUT/cut/history.csv" | head; exit 1; }
cmp "$OUT/whole/fields.csv" "$OUT/cut/fields.csv" || { echo "the restarted fields differ"; exit 1; }
# a checkpoint of another mesh is refused
rc=0
"$HSGSIM" cfd "$CASE" --out "$OUT/bad" --restart "$OUT/cut" --set cfd.mesh.cells_r=9 -q 2> "$OUT/err.txt" || rc=$?
[[ $rc -eq 2 ]] && grep -q "checkpoint is of scene disc_impeller on 8 x 16 cells" "$OUT/err.txt" || { echo "bad restart: rc $rc: $(cat "$OUT/err.txt")"; exit 1; }
# a numerical failure (here: the solids-pressure limit of the dense bed below a demanded
# dt_min) exits 3, names the time and the limit, keeps the last good state (flow.failed.h5,
# checkpoint.h5, history.csv) and writes no flow.h5
rc=0
"$HSGSIM" cfd "$CASE" --out "$OUT/fail" --set cfd.mesh.cells_r=8 --set cfd.mesh.cells_z=16 --set 'cfd.transient.dt_initial="1 ms"' \
  --set 'cfd.transient.dt_min="1 ms"' -q 2> "$OUT/fail.txt" || rc=$?
[[ $rc -eq 3 ]] || { echo "a failing run gave exit code $rc, not 3: $(cat "$OUT/fail.txt")"; exit 1; }
grep -q "below dt_min" "$OUT/fail.txt" && grep -q "t = " "$OUT/fail.txt" && grep -q "in cell" "$OUT/fail.txt" || { echo "failure message: $(cat "$OUT/fail.txt")"; exit 1; }
for f in flow.failed.h5 checkpoint.h5 history.csv; do [[ -s $OUT/fail/$f ]] || { echo "failure: missing $f"; exit 1; }; done
[[ ! -e $OUT/fail/flow.h5 ]] || { echo "a failed run wrote flow.h5"; exit 1; }
echo "transient cli: ok"
