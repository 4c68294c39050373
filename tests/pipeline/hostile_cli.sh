#!/usr/bin/env bash
# Bad input through every command (issue 10): each must exit 2 with a message that names what
# is wrong; never 1 (a bug), never a signal, never a hang (each command has 60 s).
set -uo pipefail
HSGSIM=$1 CASES=$2 OUT=$3
rm -rf "$OUT" && mkdir -p "$OUT"
n=0 bad=0
# try CODE FRAGMENT -- command...
try() {
  local code=$1 frag=$2; shift 3
  local err rc
  n=$((n + 1))
  err=$(timeout 60 "$@" 2>&1 >/dev/null); rc=$?
  if [[ $rc -ne $code || $err != *"$frag"* ]]; then
    bad=$((bad + 1))
    echo "FAIL ($rc, expected $code with '$frag'): ${*:0:12}"
    echo "     ${err:0:300}"
  fi
}
H=$HSGSIM
base=$CASES/granulation_3zone.toml
q=(-q --set 'pbm.time.end="5 s"' --set pbm.time.outputs=2)
# command lines
try 2 "" -- "$H"
try 2 "" -- "$H" frobnicate
try 2 "" -- "$H" run --out
try 2 "expected key.path=value" -- "$H" run "$base" --out "$OUT/o" --set "=3"
try 2 "empty key" -- "$H" run "$base" --out "$OUT/o" --set "pbm..time=3"
try 2 "pbm.time.end" -- "$H" run "$base" --out "$OUT/o" --set "pbm.time.end="
try 2 "pbm.time.end" -- "$H" run "$base" --out "$OUT/o" --set 'pbm.time.end="-1 s"'
try 2 "pbm.time.end" -- "$H" run "$base" --out "$OUT/o" --set 'pbm.time.end="1e400 s"'
try 2 "pbm.time.end" -- "$H" run "$base" --out "$OUT/o" --set 'pbm.time.end="nan s"'
try 2 "pbm.time.end" -- "$H" run "$base" --out "$OUT/o" --set 'pbm.time.end="3 kg"'
try 2 "pbm.time.end" -- "$H" run "$base" --out "$OUT/o" --set 'pbm.time.end="1.3 s1.0.9"'
try 2 "--max-wall" -- "$H" run "$base" --out "$OUT/o" --max-wall -1
try 2 "--max-wall" -- "$H" run "$base" --out "$OUT/o" --max-wall "5 m"
try 2 "--max-wall" -- "$H" run "$base" --out "$OUT/o" --max-wall "soon"
try 2 "" -- "$H" run "$OUT" --out "$OUT/o"
try 2 "" -- "$H" pbm /nonexistent.toml --out "$OUT/o"
# case files
printf '\x00\x01\x02garbage\xff\xfe' > "$OUT/binary.toml"
try 2 "binary.toml" -- "$H" check "$OUT/binary.toml"
: > "$OUT/empty.toml"
try 2 "nothing to check" -- "$H" check "$OUT/empty.toml"
try 2 "nothing to run" -- "$H" run "$OUT/empty.toml" --out "$OUT/o"
printf 'a = %s1%s\n' "$(printf '[%.0s' $(seq 1 3000))" "$(printf ']%.0s' $(seq 1 3000))" > "$OUT/deep.toml"
try 2 "deep.toml" -- "$H" check "$OUT/deep.toml"
printf 'x = { %s }\n' "$(for i in $(seq 1 2000); do printf 'a%d = { ' $i; done)" > "$OUT/deeptable.toml"
try 2 "deeptable.toml" -- "$H" check "$OUT/deeptable.toml"
printf '[pbm.time]\nend = "10 s"\n[pbm.time]\nend = "20 s"\n' > "$OUT/dup.toml"
try 2 "dup.toml:3" -- "$H" check "$OUT/dup.toml"
printf '[pbm.grid]\nsolid_mass = { min = "1e-12 kg", ratio = 2.0, sections = 2000000000 }\n[pbm.initial]\nnumber = "1e12 1/m3"\nsolid_mass = "1e-10 kg"\n[pbm.time]\nend = "60 s"\n' > "$OUT/sections.toml"
try 2 "sections" -- "$H" check "$OUT/sections.toml"
sed 's/^density .*/density = "1e300 kg\/m3"/' "$base" > "$OUT/dense.toml"
try 2 "material.density = \"1e300 kg/m3\": out of range" -- "$H" pbm "$OUT/dense.toml" --out "$OUT/o" -q
sed 's/^end .*/end = "1e-300 s"/' "$base" > "$OUT/tiny_end.toml"
try 2 "pbm.time.end" -- "$H" pbm "$OUT/tiny_end.toml" --out "$OUT/o" -q
try 2 "material.diameter" -- "$H" cfd "$CASES/disc_impeller_800rpm.toml" --out "$OUT/o" --set 'material.diameter="1e300 m"' -q
try 2 "snapshot_interval" -- "$H" cfd "$CASES/disc_impeller_800rpm.toml" --out "$OUT/o" --set 'cfd.transient.snapshot_interval="1e-300 s"' -q
try 2 "--restart" -- "$H" cfd "$CASES/couette_savage_sayed.toml" --out "$OUT/o" --restart "$OUT" -q
try 2 "checkpoint.h5" -- "$H" cfd "$CASES/disc_impeller_800rpm.toml" --out "$OUT/o" --restart "$OUT" -q
# dense-flow models (issue 12): each bad value names its key and what is allowed
D=$CASES/disc_impeller_800rpm.toml IP=$CASES/inclined_plane.toml
try 2 "cfd.rheology.mu_i.mu_2" -- "$H" cfd "$D" --out "$OUT/o" -q --set 'cfd.models.rheology="mu-i"' --set cfd.rheology.mu_i.mu_2=0.2
try 2 "cfd.models.rheology" -- "$H" cfd "$D" --out "$OUT/o" -q --set 'cfd.models.rheology="bingham"'
try 2 "cfd.rheology.blend.width" -- "$H" cfd "$D" --out "$OUT/o" -q --set cfd.rheology.blend.width=-1
try 2 'allowed: "mu-i"' -- "$H" cfd "$IP" --out "$OUT/o" -q --set 'cfd.models.rheology="mu-i+kinetic"'
try 2 "cfd.inclined_plane.angle" -- "$H" cfd "$IP" --out "$OUT/o" -q --set 'cfd.inclined_plane.angle="95 deg"'
try 2 "cfd.inclined_plane.alpha" -- "$H" cfd "$IP" --out "$OUT/o" -q --set cfd.inclined_plane.alpha=0.7
try 2 "cfd.inclined_plane.depth" -- "$H" cfd "$IP" --out "$OUT/o" -q --set 'cfd.inclined_plane.depth="1 mm"'
try 2 "cfd.models.solids_pressure_gradient" -- "$H" cfd "$CASES/couette_savage_sayed.toml" --out "$OUT/o" -q --set 'cfd.models.solids_pressure_gradient="alpha"'
try 2 "cfd.mean_free_path.length" -- "$H" cfd "$D" --out "$OUT/o" -q --set 'cfd.mean_free_path.length="1 mm"'
try 2 "cfd.mean_free_path.length" -- "$H" cfd "$D" --out "$OUT/o" -q --set 'cfd.models.mean_free_path="sinclair-jackson"' --set 'cfd.mean_free_path.length="-1 mm"'
try 2 "cfd.viscosity.khain_meerson.alpha_star_max" -- "$H" cfd "$D" --out "$OUT/o" -q --set 'cfd.models.viscosity="khain-meerson"' --set cfd.viscosity.khain_meerson.alpha_star_max=0.7
try 2 "cfd.viscosity.bocquet.beta" -- "$H" cfd "$D" --out "$OUT/o" -q --set 'cfd.models.viscosity="bocquet"' --set cfd.viscosity.bocquet.beta=0
try 2 "cfd.rheology.theta_production" -- "$H" cfd "$CASES/couette_savage_sayed.toml" --out "$OUT/o" -q --set 'cfd.models.temperature="algebraic"' --set 'cfd.rheology.theta_production="weighted"'
try 2 "cfd.rheology.blend.variable" -- "$H" cfd "$D" --out "$OUT/o" -q --set 'cfd.rheology.blend.variable="pressure"'
try 2 "cfd.rheology.blend.alpha" -- "$H" cfd "$D" --out "$OUT/o" -q --set cfd.rheology.blend.alpha=1.5
try 3 "no steady flow" -- "$H" cfd "$IP" --out "$OUT/o3" -q --set 'cfd.inclined_plane.angle="34 deg"'
rm -rf "$OUT/o3"
# snapshots
echo "not xml" > "$OUT/bad.vtu"
try 2 "bad.vtu" -- "$H" compartments "$OUT/bad.vtu" --out "$OUT/o"
echo "not hdf5" > "$OUT/bad.h5"
try 2 "bad.h5" -- "$H" compartments "$OUT/bad.h5" --out "$OUT/o"
printf '# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\nCELLS 1 4\n3 0 1 7\nCELL_TYPES 1\n5\n' > "$OUT/badid.vtk"
try 2 "badid.vtk" -- "$H" compartments "$OUT/badid.vtk" --out "$OUT/o"
try 2 "--field" -- "$H" compartments "$OUT/bad.vtu" --out "$OUT/o" --field nonsense
try 2 "" -- "$H" compartments "$OUT/bad.vtu" --out "$OUT/o" --method magic
[[ -e $OUT/o ]] && { echo "FAIL: a rejected run left $OUT/o: $(ls -A "$OUT/o")"; bad=$((bad + 1)); }
echo "$((n - bad)) passed, $bad failed"
[[ $bad -eq 0 ]]
