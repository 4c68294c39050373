#!/usr/bin/env bash
# hsgsim cfd on the disc impeller end to end (coarse mesh, short run): every output with its
# columns; SIGINT writes a checkpoint and exits 130; --restart from it gives the same
# history.csv, flow.h5 fields, snapshot files and flow_series.pvd as the run that was not
# interrupted; the wall-clock limit ends a run like a signal; a restart from a checkpoint of
# another case (other mesh, speed, restitution) or a damaged one (NaN time, short or negative
# alpha, truncated) is a clear error (exit 2); absurd intervals are refused at once (exit 2,
# no hang); a numerical failure exits 3 with the last good state.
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
# the algebraic multigrid for the velocity and energy systems (where the build has hypre): the
# ILU run's torque to the solvers' tolerance
if "$HSGSIM" check "$CASE" --set cfd.transient.velocity_solver='"amg"' >/dev/null 2>&1; then
  "$HSGSIM" cfd "$CASE" --out "$OUT/amg" "${short[@]}" --set cfd.transient.velocity_solver='"amg"'
  paste -d, <(tail -1 "$OUT/whole/history.csv") <(tail -1 "$OUT/amg/history.csv") | awk -F, -v n="$(head -1 "$OUT/whole/history.csv" | awk -F, '{ print NF }')" '
    { a = $3; b = $(n + 3); d = a - b; if (d < 0) d = -d; if (!(d <= 1e-4 * (a < 0 ? -a : a))) { print "amg torque " b " against ilu " a; exit 1 }
      if ($(2 * n) != 0) { print "amg: " $(2 * n) " direct fallbacks"; exit 1 } }' || exit 1
  echo "velocity_solver = amg: the ilu run's torque"
fi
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
# the snapshot series belongs to the case (k snapshot_interval from t = 0), not to the restart
[[ $(ls "$OUT/whole/snapshots" | head -1) == flow_000.000000s.vtu ]] || { echo "no snapshot of the initial state: $(ls "$OUT/whole/snapshots" | head -1)"; exit 1; }
diff <(ls "$OUT/whole/snapshots") <(ls "$OUT/cut/snapshots") || { echo "the restarted run's snapshots differ"; exit 1; }
cmp "$OUT/whole/flow_series.pvd" "$OUT/cut/flow_series.pvd" || { echo "the restarted flow_series.pvd differs"; diff "$OUT/whole/flow_series.pvd" "$OUT/cut/flow_series.pvd" | head; exit 1; }
# refused restarts: exit 2 with the message fragment; nothing written to the output directory
refused() {  # refused DIR FRAGMENT ARGS...
  local d=$1 frag=$2 rc=0
  shift 2
  "$HSGSIM" cfd "$CASE" --out "$OUT/refused" --restart "$d" "${short[@]}" "$@" 2> "$OUT/err.txt" || rc=$?
  [[ $rc -eq 2 ]] && grep -qF -- "$frag" "$OUT/err.txt" || { echo "restart from $d $*: rc $rc, expected 2 with '$frag': $(cat "$OUT/err.txt")"; exit 1; }
  [[ ! -e $OUT/refused/checkpoint.h5 && ! -e $OUT/refused/flow.h5 ]] || { echo "a refused restart wrote outputs"; exit 1; }
}
refused "$OUT/cut" "material.restitution: 0.9 in the checkpoint, 0.8 in the case" --set material.restitution=0.8
refused "$OUT/cut" 'cfd.disc_impeller.speed: "800 rpm" in the checkpoint, "900 rpm" in the case' --set 'cfd.disc_impeller.speed="900 rpm"'
refused "$OUT/cut" 'cfd.transient.solids_pressure: (not given: explicit) in the checkpoint, "implicit" in the case' --set 'cfd.transient.solids_pressure="implicit"'
# damaged checkpoints (h5py edits copies)
damage() {  # damage NAME PYTHON-STATEMENTS (f is the open file)
  mkdir -p "$OUT/$1" && cp "$OUT/cut/checkpoint.h5" "$OUT/$1/"
  /usr/bin/python3 -c "import h5py, numpy as np
f = h5py.File('$OUT/$1/checkpoint.h5', 'r+')
$2
f.close()"
}
damage nan_time "s = f['/flow/scalars'][:]; s[0] = np.nan; del f['/flow/scalars']; f['/flow/scalars'] = s"
refused "$OUT/nan_time" "$OUT/nan_time/checkpoint.h5: /flow/scalars: time = nan; allowed: finite, >= 0 s"
damage short_alpha "a = f['/flow/alpha'][:5]; del f['/flow/alpha']; f['/flow/alpha'] = a"
refused "$OUT/short_alpha" "$OUT/short_alpha/checkpoint.h5: /flow/alpha: has 5 values; the grid 8 x 16 needs 128 (one per cell)"
damage negative_alpha "a = f['/flow/alpha'][:]; a[7] = -0.25; del f['/flow/alpha']; f['/flow/alpha'] = a"
refused "$OUT/negative_alpha" "/flow/alpha: alpha_s = -0.25 in cell 7; allowed: 0 <= alpha_s < 1"
damage no_theta "del f['/flow/theta']"
refused "$OUT/no_theta" "$OUT/no_theta/checkpoint.h5: /flow/theta: missing"
mkdir -p "$OUT/truncated" && head -c 20000 "$OUT/cut/checkpoint.h5" > "$OUT/truncated/checkpoint.h5"
refused "$OUT/truncated" "$OUT/truncated/checkpoint.h5: "
grep -q "cannot read it" "$OUT/err.txt" || { echo "truncated checkpoint: $(cat "$OUT/err.txt")"; exit 1; }
# intervals far below the run (the issue's 1e-300 s spun forever, deaf to signals): refused at once
for key in snapshot_interval sample_interval; do
  rc=0
  timeout 20 "$HSGSIM" cfd "$CASE" --out "$OUT/tiny" "${short[@]}" --set "cfd.transient.$key=\"1e-300 s\"" 2> "$OUT/err.txt" || rc=$?
  [[ $rc -eq 2 ]] && grep -q "cfd.transient.$key = \"1e-300 s\": allowed: >= end / " "$OUT/err.txt" || { echo "$key 1e-300 s: rc $rc: $(cat "$OUT/err.txt")"; exit 1; }
done
# the wall-clock limit ends a run as a signal does: checkpoint, exit 130, how to continue
rc=0
"$HSGSIM" cfd "$CASE" --out "$OUT/wall" "${short[@]}" --set 'cfd.transient.end="20 s"' --max-wall 1 2> "$OUT/err.txt" || rc=$?
[[ $rc -eq 130 ]] && grep -q "the wall-clock limit of 1 s (--max-wall) was reached at t = " "$OUT/err.txt" && grep -q -- "--restart $OUT/wall" "$OUT/err.txt" \
  || { echo "wall limit: rc $rc: $(cat "$OUT/err.txt")"; exit 1; }
[[ -s $OUT/wall/checkpoint.h5 && ! -e $OUT/wall/flow.h5 ]] || { echo "wall limit: no checkpoint, or a flow.h5"; exit 1; }
t1=$(sed -n 's/.*was reached at t = \([0-9.e+-]*\) s.*/\1/p' "$OUT/err.txt")
rc=0
"$HSGSIM" cfd "$CASE" --out "$OUT/wall" --restart "$OUT/wall" "${short[@]}" --set 'cfd.transient.end="20 s"' --max-wall 1 2> "$OUT/err.txt" || rc=$?
t2=$(sed -n 's/.*was reached at t = \([0-9.e+-]*\) s.*/\1/p' "$OUT/err.txt")
[[ $rc -eq 130 ]] && awk -v a="$t1" -v b="$t2" 'BEGIN { exit !(b > a) }' || { echo "the continued run: rc $rc, t $t1 -> $t2: $(cat "$OUT/err.txt")"; exit 1; }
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
