#!/usr/bin/env bash
# A granulation over its stages (issue 11), end to end on a small staged case (an 8 x 24 mesh,
# 70 s of process): the outputs, the inventory and beta0 consistent across flow, network and
# population (asserted as numbers), the liquid added, a run stopped by --max-wall and continued
# with --restart equal to one that was not (and so the run deterministic), and bad stage keys
# refused with exit 2 before any work.
set -uo pipefail
H=$1 CASES=$2 OUT=$3
rm -rf "$OUT" && mkdir -p "$OUT"
fail() { echo "FAIL: $*"; exit 1; }
expect() {  # expect CODE FRAGMENT -- command...
  local code=$1 frag=$2; shift 3
  local err rc
  err=$("$@" 2>&1 >/dev/null); rc=$?
  [[ $rc -eq $code ]] || fail "exit $rc (expected $code) from: $* :: $err"
  [[ $err == *"$frag"* ]] || fail "stderr lacks '$frag' from: $* :: $err"
}
# the small case: the default process on a coarse mesh, short stages
/usr/bin/python3 - "$CASES/disc_impeller_process.toml" "$OUT/small.toml" <<'PY' || fail "cannot write the small case"
import sys
s = open(sys.argv[1]).read()
for a, b in [('duration   = "30 s"', 'duration   = "10 s"'), ('duration    = "2 min"', 'duration    = "30 s"'),
             ('duration = "5 min"', 'duration = "30 s"'), ('liquid_rate = "6.6e-5 kg/s"', 'liquid_rate = "2e-4 kg/s"'),
             ('cells_r = 16', 'cells_r = 8'), ('cells_z = 48', 'cells_z = 24'), ('flow_tolerance  = 0.1', 'flow_tolerance  = 0.25'),
             ('efficiency = 5e-6', 'efficiency = 2e-5')]:
    assert a in s, a
    s = s.replace(a, b)
open(sys.argv[2], "w").write(s)
PY
small=$OUT/small.toml
start=$(date +%s%N)
"$H" run "$small" --out "$OUT/a" -q || fail "the staged run: exit $?"
ms=$(( ($(date +%s%N) - start) / 1000000 ))
for f in timeline.csv beta0_by_flow.csv pbm.h5 summary.csv report.html process_checkpoint.h5 flows/01-dry_mixing/flow.h5 flows/01-dry_mixing/network.h5; do
  [[ -s $OUT/a/$f ]] || fail "missing $f: $(ls "$OUT/a")"
done
head -1 "$OUT/a/timeline.csv" | grep -q '^time_s,stage,d10_m,d50_m,d90_m,liquid_solid_ratio,torque_N_m,mean_beta0_m2_5_s,compartments,flow_solves' \
  || fail "timeline.csv header: $(head -1 "$OUT/a/timeline.csv")"
grep -q '^status = "complete"' "$OUT/a/status.toml" || fail "status: $(cat "$OUT/a/status.toml")"
if /usr/bin/python3 -c 'import matplotlib' 2>/dev/null && [[ ${HSGSIM_PLOTS:-on} != off ]]; then
  [[ -s $OUT/a/timeline.png ]] || fail "timeline.png missing"
  grep -q 'data:image/png;base64,' "$OUT/a/report.html" || fail "report.html embeds no image"
fi
/usr/bin/python3 - "$OUT/a" "$small" <<'PY' || fail "inventory, beta0 or liquid inconsistent"
import csv, glob, math, re, sys, h5py
d, case = sys.argv[1], sys.argv[2]
rows = list(csv.DictReader(open(d + "/timeline.csv")))
flows = list(csv.DictReader(open(d + "/beta0_by_flow.csv")))
assert len(flows) >= 3, len(flows)
mass = {}
for r in rows:  # the population's mass (solid + liquid) at each time
    mass.setdefault(float(r["time_s"]), float(r["solid_mass_kg"]) + float(r["liquid_mass_kg"]))
worst = {"inventory": 0.0, "beta0": 0.0, "m_n": 0.0}
for k, fl in enumerate(flows, 1):
    fd = glob.glob(f"{d}/flows/{k:02d}-*")[0]
    with h5py.File(fd + "/flow.h5", "r") as f, h5py.File(fd + "/network.h5", "r") as n:
        a, V, b = f["fields/alpha_s"][()], f["mesh/cell_volume"][()], f["fields/beta0"][()]
        rho = float(fl["density_kg_m3"])
        # 1. the flow's solids are the population's granules: sum alpha V rho_envelope = their mass
        flow_mass = (a * V).sum() * rho
        pop = mass[float(fl["time_s"])]
        worst["inventory"] = max(worst["inventory"], abs(flow_mass / pop - 1))
        # 2. the flow's solids-weighted beta0 is the network's, and the one of beta0_by_flow
        fb = (a * V * b).sum() / (a * V).sum()
        na, nv, nb = n["network/alpha_s"][()], n["network/volume"][()], n["network/beta0"][()]
        nbm = (na * nv * nb).sum() / (na * nv).sum()
        worst["beta0"] = max(worst["beta0"], abs(fb / nbm - 1), abs(float(fl["mean_beta0_m2_5_s"]) / nbm - 1))
        # 3. one material: the flow's beta0 field is Eq. 8.5 with m_n the flow's particle, the
        #    granule of the Sauter diameter and the envelope density of beta0_by_flow
        dm = float(fl["diameter_m"])
        mn = rho * math.pi * dm ** 3 / 6
        worst["m_n"] = max(worst["m_n"], abs(mn / float(fl["mean_mass_kg"]) - 1))
        th = f["fields/Theta"][()]
        dense = a > 0.1
        g0 = 1 / (1 - (a[dense] / 0.63) ** (1 / 3))  # Eq. 8.6, packing_limit 0.63
        eq85 = 2e-5 * g0 * (3 * mn * th[dense] / rho) ** 0.5
        worst["m_n"] = max(worst["m_n"], float(abs(b[dense] / eq85 - 1).max()))
assert worst["inventory"] < 2e-8 and worst["beta0"] < 2e-8 and worst["m_n"] < 2e-8, worst  # the CSVs hold 9 digits
# 4. the liquid added is the stages' rate x duration (2e-4 kg/s for 30 s)
last = rows[-1]
assert abs(float(last["liquid_mass_kg"]) / 6e-3 - 1) < 1e-6, last["liquid_mass_kg"]
# 5. solid mass kept (no nucleation, no layering) and growth only after the liquid came
solid = [float(r["solid_mass_kg"]) for r in rows]
assert max(solid) / min(solid) - 1 < 1e-9, (min(solid), max(solid))
d50 = {r["stage"]: float(r["d50_m"]) for r in rows}
assert abs(float(rows[0]["d50_m"]) / d50["dry mixing"] - 1) < 1e-12, "the dry stage grew"
assert d50["wet massing"] > 1.2 * d50["dry mixing"], d50
print(f"process: {len(flows)} flows; inventory {worst['inventory']:.1e}, beta0 {worst['beta0']:.1e}, m_n {worst['m_n']:.1e}; "
      f"d50 {1e3 * float(rows[0]['d50_m']):.4g} -> {1e3 * float(last['d50_m']):.4g} mm")
PY
# a run stopped by the wall-clock limit, continued with --restart: the same timeline
limit=$(( ms * 30 / 100000 + 1 ))  # the first run draws its plots too
HSGSIM_PLOTS=off "$H" run "$small" --out "$OUT/b" -q --max-wall "$limit"; rc=$?
if [[ $rc -eq 130 && -s $OUT/b/process_checkpoint.h5 ]]; then
  HSGSIM_PLOTS=off "$H" run "$small" --out "$OUT/b" -q --restart "$OUT/b" || fail "--restart: exit $?"
  cmp "$OUT/a/timeline.csv" "$OUT/b/timeline.csv" || fail "the restarted run's timeline differs"
  diff <(cut -d, -f1-19 "$OUT/a/beta0_by_flow.csv") <(cut -d, -f1-19 "$OUT/b/beta0_by_flow.csv") || fail "the restarted run's flows differ"
  echo "restart: stopped at --max-wall $limit s and continued: the same timeline"
else
  echo "note: --max-wall $limit s gave exit $rc (the run was too fast to stop mid-way); comparing a second run instead"
  cmp "$OUT/a/timeline.csv" "$OUT/b/timeline.csv" || fail "two identical runs differ"
fi
# a stage's flow from a snapshot (here the first run's own dry flow.h5, standing for another
# code's): the same compartments, so the same dry stage; no torque
sed "s|^mechanisms = \[\]|mechanisms = []\nsnapshot = \"$OUT/a/flows/01-dry_mixing/flow.h5\"|" "$small" > "$OUT/snap.toml"
HSGSIM_PLOTS=off "$H" run "$OUT/snap.toml" --out "$OUT/s" -q || fail "a snapshot stage: exit $?"
diff <(grep ',dry mixing,' "$OUT/a/timeline.csv" | cut -d, -f1-6,8-) <(grep ',dry mixing,' "$OUT/s/timeline.csv" | cut -d, -f1-6,8-) \
  || fail "the snapshot's dry stage differs from the solved one"
grep ',dry mixing,' "$OUT/s/timeline.csv" | head -1 | cut -d, -f7 | grep -q nan || fail "a snapshot stage should have no torque"
echo "snapshot stage: the dry stage from the snapshot equals the solved one"
# --set reaches the flows and the population: a coarser mesh and a looser PBM tolerance
HSGSIM_PLOTS=off "$H" run "$small" --out "$OUT/set" -q --set cfd.mesh.cells_z=16 --set pbm.solver.rtol=1e-4 || fail "--set: exit $?"
/usr/bin/python3 - "$OUT/set" <<'PY' || fail "--set did not reach the flow or the population"
import sys, h5py
d = sys.argv[1]
with h5py.File(d + "/flows/01-dry_mixing/flow.h5", "r") as f:
    assert f["mesh/cell_volume"].shape[0] == 8 * 16, f["mesh/cell_volume"].shape
with h5py.File(d + "/pbm.h5", "r") as p:
    assert "rtol = 0.0001" in p["case_effective"][()].decode()
PY
# the binder as nuclei into the compartment of the highest beta0: 2e-4 kg/s of liquid for 30 s in
# nuclei of 2e-10 kg solid + 2e-10 kg liquid: 6e-3 kg of liquid, and as much solid gained
sed 's|^liquid_as   = "rewetting"|liquid_as = "nuclei"\nliquid_to = "highest-beta0"\nnucleus_solid_mass = "2e-10 kg"\nnucleus_liquid_mass = "2e-10 kg"|' "$small" > "$OUT/nuclei.toml"
HSGSIM_PLOTS=off "$H" run "$OUT/nuclei.toml" --out "$OUT/n" -q || fail "nuclei: exit $?"
/usr/bin/python3 - "$OUT/n/timeline.csv" <<'PY' || fail "the nuclei's liquid or solid is wrong"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
s0, s1, l1 = float(rows[0]["solid_mass_kg"]), float(rows[-1]["solid_mass_kg"]), float(rows[-1]["liquid_mass_kg"])
assert abs(l1 / 6e-3 - 1) < 1e-6, l1
assert abs((s1 - s0) / 6e-3 - 1) < 1e-6, (s0, s1)
print(f"nuclei: liquid {l1:.9g} kg, solid gained {s1 - s0:.9g} kg (exact 6e-3 each)")
PY
# the wet restitution from the viscous Stokes number (Ennis et al. 1991): each flow's e is the
# formula's at its granules and the previous flow's Theta, with the smooth floor where pairs stick
sed -e 's/^restitution        = \[0.9, 0.8, 0.65, 0.5\].*$//' -e 's/^\[process.wetting\]/[process.wetting.stokes]\nbinder_viscosity = "5 mPa s"\nasperity = "1 um"\n\n&/' "$small" > "$OUT/stokes.toml"
start=$(date +%s%N)
HSGSIM_PLOTS=off "$H" run "$OUT/stokes.toml" --out "$OUT/st" -q || fail "stokes: exit $?"
ms_st=$(( ($(date +%s%N) - start) / 1000000 ))
/usr/bin/python3 - "$OUT/st/beta0_by_flow.csv" <<'PY' || fail "the Stokes restitution is not Ennis' formula"
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
mu, ha, f, e0, rl = 0.005, 1e-6, 0.3, 0.9, 1000.0
wet = 0
for prev, r in zip(rows, rows[1:]):
    d, rho, ls, th = float(r["diameter_m"]), float(r["density_kg_m3"]), float(r["liquid_solid_ratio"]), float(prev["mean_theta_m2_s2"])
    h = ls / (1 + ls) * rho * d / (6 * rl)
    e = e0
    if h > ha:
        st = 4 * rho * d * 4 * math.sqrt(th / math.pi) / (9 * mu)
        crit = (1 + 1 / e0) * math.log(h / ha)
        assert abs(float(r["stokes_number"]) / st - 1) < 1e-6 and abs(float(r["critical_stokes_number"]) / crit - 1) < 1e-6, (r, st, crit)
        ew = e0 * (1 - crit / st)
        e = min(e0, f + 0.1 * f * math.log1p(math.exp((ew - f) / (0.1 * f))))
        wet += 1
    assert abs(float(r["restitution"]) - e) < 1e-7, (r["flow"], r["restitution"], e)
assert wet >= 2, wet
print(f"stokes: {wet} wet flows, e = {', '.join(r['restitution'][:5] for r in rows)}")
PY
# stopped part-way and restarted: e follows the last flow's Theta, and the restart the same flows
HSGSIM_PLOTS=off "$H" run "$OUT/stokes.toml" --out "$OUT/st2" -q --max-wall $(( ms_st * 45 / 100000 + 1 )); rc=$?
if [[ $rc -eq 130 ]]; then
  HSGSIM_PLOTS=off "$H" run "$OUT/stokes.toml" --out "$OUT/st2" -q --restart "$OUT/st2" || fail "stokes --restart: exit $?"
  cmp "$OUT/st/timeline.csv" "$OUT/st2/timeline.csv" || fail "the restarted Stokes run's timeline differs"
  echo "stokes: stopped and restarted: the same timeline"
else
  echo "note: the Stokes run was too fast to stop mid-way (exit $rc)"
fi
# a sweep of processes, serial and under mpirun with 2 ranks: the same table
# (with the multigrid pressure solver where the build has hypre: its MPI starts as a singleton in
# each child, also when the sweep itself runs under mpirun)
mg=()
"$H" check "$small" --set cfd.transient.pressure_solver='"multigrid"' >/dev/null 2>&1 && mg=(--set cfd.transient.pressure_solver='"multigrid"')
HSGSIM_PLOTS=off "$H" sweep "$small" -q -j 2 --out "$OUT/sw" "${mg[@]}" --vary 'cfd.disc_impeller.speed="600 rpm","800 rpm"' || fail "sweep of a process: exit $?"
awk -F, 'NR > 1 && ($3 != "complete" || $4 == "" || $6 == "" || $8 == "") { exit 1 }' "$OUT/sw/sweep.csv" || fail "sweep.csv of a process: $(cat "$OUT/sw/sweep.csv")"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
if command -v mpirun >/dev/null && timeout 60 mpirun -np 2 /bin/true >/dev/null 2>&1; then
  HSGSIM_PLOTS=off timeout 300 mpirun -np 2 "$H" sweep "$small" -q --out "$OUT/swm" "${mg[@]}" --vary 'cfd.disc_impeller.speed="600 rpm","800 rpm"' \
    || fail "mpirun -np 2 hsgsim sweep of a process: exit $?"
  diff <(cut -d, -f1-8 "$OUT/sw/sweep.csv") <(cut -d, -f1-8 "$OUT/swm/sweep.csv") || fail "the MPI sweep of processes differs from the serial one"
  echo "sweep: serial and 2 MPI ranks give the same table"
else
  echo "note: mpirun cannot start 2 processes here; the MPI sweep of processes is skipped"
fi
# bad inputs: exit 2 naming the key and what is allowed, no output directory
bad() {  # bad FRAGMENT SED-EXPRESSION
  sed "$2" "$small" > "$OUT/bad.toml"
  expect 2 "$1" -- "$H" run "$OUT/bad.toml" --out "$OUT/never" -q
  [[ -e $OUT/never ]] && fail "a rejected case created its output directory"
  return 0
}
bad "process.stages.durration" 's/^duration   = "10 s"/durration = "10 s"/'
bad "process.stages.duration" 's/^duration   = "10 s"/duration = "-10 s"/'
bad "wrong unit: expected a time" 's/^duration   = "10 s"/duration = "10 kg"/'
bad "allowed: rewetting, nuclei" 's/^liquid_as   = "rewetting"/liquid_as = "spray"/'
bad "unknown mechanism 'breakage'" 's/^mechanisms = \[\]/mechanisms = ["breakage"]/'
bad "pbm.time" 's/^\[pbm.aggregation\]/[pbm.time]\nend = "1 min"\n\n[pbm.aggregation]/'
bad "one value per row" 's/^restitution        = \[0.9, 0.8, 0.65, 0.5\]/restitution = [0.9, 0.8]/'
bad "not both" 's/^\[process.wetting\]/[process.wetting.stokes]\n\n&/'
bad "allowed: floor < material.restitution" 's/^restitution        = \[0.9, 0.8, 0.65, 0.5\].*$//;s/^\[process.wetting\]/[process.wetting.stokes]\nfloor = 0.95\n\n&/'
bad "process.stages[1].name" 's/^name        = "liquid addition"/name = "a\/b"/'
bad "no such file" 's/^mechanisms = \[\]/mechanisms = []\nsnapshot = "nowhere.vtu"/'
expect 2 "process checkpoint" -- "$H" run "$small" --out "$OUT/c" -q --restart "$OUT/a/flows"
echo "process_cli: ok ($ms ms for the staged run)"
