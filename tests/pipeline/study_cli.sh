#!/usr/bin/env bash
# hsgsim study (issue 11): the inclined plane's surface velocity against Bagnold converges at
# the order its sqrt(h - y) singularity allows (1.5); the steady Couette torque against its
# Richardson extrapolation at order 2 (docs/cfd.md measured 2.00/2.01); bad --ladder input exits 2.
set -uo pipefail
H=$1 CASES=$2 OUT=$3
rm -rf "$OUT" && mkdir -p "$OUT"
fail() { echo "FAIL: $*"; exit 1; }
num_in() { /usr/bin/python3 -c "import sys; v=float(sys.argv[1]); sys.exit(0 if float(sys.argv[2]) <= v <= float(sys.argv[3]) else 1)" "$@"; }

"$H" study "$CASES/inclined_plane.toml" -q --out "$OUT/ip" --ladder cfd.mesh.cells=25,50,100,200 || fail "inclined plane study: exit $?"
head -1 "$OUT/ip/study.csv" | grep -qx 'setting,quantity,value,error,observed_order,gci,wall_s,peak_rss_MB,reference' || fail "header"
row=$(grep '^200,surface_velocity_m_s' "$OUT/ip/study.csv") || fail "no 200-cell row"
[[ $row == *"analytic (Bagnold)" ]] || fail "reference: $row"
num_in "$(echo "$row" | cut -d, -f4)" 0 5e-5 || fail "error of the 200-cell run: $row"
num_in "$(echo "$row" | cut -d, -f5)" 1.4 1.7 || fail "observed order: $row"
e25=$(grep '^25,surface_velocity_m_s' "$OUT/ip/study.csv" | cut -d, -f4)
num_in "$e25" 1e-4 1e-3 || fail "error of the 25-cell run $e25"

"$H" study "$CASES/couette_savage_sayed.toml" -q --out "$OUT/c" --ladder cfd.mesh.cells=200,100,50,25 || fail "Couette study: exit $?"
row=$(grep '^200,torque_N_m' "$OUT/c/study.csv") || fail "no 200-cell torque row"
[[ $row == *",richardson" ]] || fail "reference: $row"
num_in "$(echo "$row" | cut -d, -f5)" 1.8 2.1 || fail "observed order of the torque: $row"
num_in "$(echo "$row" | cut -d, -f4)" 0 2e-4 || fail "error of the 200-cell torque: $row"

# zipped ladders: a second key that follows the first (here held at the case's value) names the
# setting with both values and leaves the numbers those of the one-key study
"$H" study "$CASES/couette_savage_sayed.toml" -q --out "$OUT/z" --ladder cfd.mesh.cells=200,100,50 --ladder cfd.couette.mean_alpha=0.5,0.5,0.5 \
  || fail "zipped study: exit $?"
zrow=$(grep '^200x0.5,torque_N_m' "$OUT/z/study.csv") || fail "no 200x0.5 torque row: $(cat "$OUT/z/study.csv")"
[[ $(echo "$zrow" | cut -d, -f3) == $(echo "$row" | cut -d, -f3) ]] || fail "the zipped study's torque differs: $zrow vs $row"

expect2() {
  local frag=$1; shift
  local err; err=$("$H" "$@" 2>&1 >/dev/null); local rc=$?
  [[ $rc -eq 2 && $err == *"$frag"* ]] || fail "expected exit 2 with '$frag', got $rc: ${err:0:300}"
}
expect2 "allowed: a number" study "$CASES/couette_savage_sayed.toml" --out "$OUT/bad" --ladder 'cfd.models.viscosity="gidaspow","syamlal"'
expect2 "allowed: two or more" study "$CASES/couette_savage_sayed.toml" --out "$OUT/bad" --ladder cfd.mesh.cells=50
expect2 "given twice" study "$CASES/couette_savage_sayed.toml" --out "$OUT/bad" --ladder cfd.mesh.cells=50,50
expect2 "allowed: ladders of equal length" study "$CASES/couette_savage_sayed.toml" --out "$OUT/bad" --ladder cfd.mesh.cells=50,100 --ladder cfd.couette.mean_alpha=0.5,0.51,0.52
expect2 "the key is given twice" study "$CASES/couette_savage_sayed.toml" --out "$OUT/bad" --ladder cfd.mesh.cells=50,100 --ladder cfd.mesh.cells=25,50
expect2 "not in {cfd}" study "$CASES/couette_savage_sayed.toml" --out "$OUT/bad" --ladder cfd.mesh.cells=50,100 --only pbm
expect2 "--target" study "$CASES/couette_savage_sayed.toml" --out "$OUT/bad" --ladder cfd.mesh.cells=50,100 --target 2
expect2 "cfd.mesh.cells" study "$CASES/couette_savage_sayed.toml" --out "$OUT/bad" --ladder cfd.mesh.cells=50,1
[[ -e $OUT/bad ]] && fail "a rejected study left $OUT/bad"
echo "study_cli: ok"
