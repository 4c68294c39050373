#!/usr/bin/env bash
# The annular Couette case marched in time (2D two-fluid solver) and solved steady (1D Newton)
# through the command line: the torques per metre of height agree within 1 %. Solved steady at
# mean alpha 0.6299 (1e-4 below the packing limit, where the friction law diverges) the result
# carries a warning naming the cause and the value, on stderr and in flow.h5's status; at 0.3
# there is none.
set -euo pipefail
HSGSIM=$1 CASE=$2 OUT=$3
rm -rf "$OUT"
"$HSGSIM" cfd "$CASE" --out "$OUT/transient" -q
"$HSGSIM" cfd "$CASE" --out "$OUT/steady" --set 'cfd.couette.model="steady"' -q 2> "$OUT/steady.err"
# the 2D cell is half the gap (10 mm) high; history.csv: torque_N_m is column 3 (transient), 5 (steady)
t2d=$(awk -F, 'END { print $3 / 0.01 }' "$OUT/transient/history.csv")
t1d=$(awk -F, 'NR == 2 { print $5 }' "$OUT/steady/history.csv")
awk -v a="$t2d" -v b="$t1d" 'BEGIN { d = a / b - 1; printf "transient %.6g, steady %.6g N m per m: %+.3f %%\n", a, b, 100 * d; exit (d < -0.01 || d > 0.01) }'
grep -q "^time_s,dt_s,torque_N_m" "$OUT/transient/history.csv"
! grep -q "warning" "$OUT/steady.err" || { echo "a warning at mean alpha 0.3: $(cat "$OUT/steady.err")"; exit 1; }
# near the packing limit
"$HSGSIM" cfd "$CASE" --out "$OUT/dense" --set 'cfd.couette.model="steady"' --set cfd.couette.mean_alpha=0.6299 -q 2> "$OUT/dense.err"
grep -q "warning: mean alpha 0.6299 is 0.0001 below packing_limit 0.63, where the frictional pressure (johnson-jackson law) diverges" "$OUT/dense.err" \
  && grep -q "cells lie in the regularisation band" "$OUT/dense.err" || { echo "no packing-limit warning: $(cat "$OUT/dense.err")"; exit 1; }
torque=$(awk -F, 'NR == 2 { print $5 }' "$OUT/dense/history.csv")
grep -q "the torque $(printf '%.4g' "$torque") N m per m of height is dominated by this divergence" "$OUT/dense.err" || { echo "the warning does not name the torque $torque"; exit 1; }
/usr/bin/python3 -c "
import h5py, sys
s = h5py.File('$OUT/dense/flow.h5')['/'].attrs['status']
s = s.decode() if isinstance(s, bytes) else s
sys.exit(0 if s.startswith('complete; warning: mean alpha 0.6299') else 'flow.h5 status: ' + s)"
echo "couette transient cli: ok"
