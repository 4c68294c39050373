#!/usr/bin/env bash
# Hostile command lines (issue 10): no shell runs a path, an unusable --out is refused before
# any work, a failed run leaves no empty directory, status.toml marks every output set, the
# chain's structure is checked before the flow runs, a case over 64 KiB is kept whole.
set -uo pipefail
HSGSIM=$1 CASES=$2 OUT=$3
rm -rf "$OUT" && mkdir -p "$OUT"
fail() { echo "FAIL: $*"; exit 1; }
# expect CODE FRAGMENT -- command...: the exit code and a fragment of stderr
expect() {
  local code=$1 frag=$2; shift 3
  local err rc
  err=$("$@" 2>&1 >/dev/null); rc=$?
  [[ $rc -eq $code ]] || fail "exit $rc (expected $code) from: $* :: $err"
  [[ $err == *"$frag"* ]] || fail "stderr lacks '$frag' from: $* :: $err"
}
small=(--set 'pbm.time.end="20 s"' --set pbm.time.outputs=3 -q)

# 1. a quote in --out is data: no command runs, the plot is written where asked
evil="$OUT/x'; touch $OUT/PWNED; echo '"
"$HSGSIM" run "$CASES/granulation_3zone.toml" --out "$evil" "${small[@]}" || fail "run with a quoted --out exited $?"
[[ -e $OUT/PWNED ]] && fail "a shell ran the --out path"
[[ -s $evil/psd.png && -s $evil/pbm.h5 ]] || fail "outputs missing under the quoted --out: $(ls "$evil")"
grep -q '^status = "complete"' "$evil/status.toml" || fail "status.toml: $(cat "$evil/status.toml")"
"$HSGSIM" run "$CASES/granulation_3zone.toml" --out "$OUT/it's_run" "${small[@]}" && [[ -s "$OUT/it's_run/psd.png" ]] || fail "it's_run lost psd.png"

# 2. unusable --out: refused at once, naming --out
touch "$OUT/a_file"
expect 2 "--out $OUT/a_file: exists and is not a directory" -- "$HSGSIM" run "$CASES/granulation_3zone.toml" --out "$OUT/a_file" "${small[@]}"
expect 2 "--out /dev/full: exists and is not a directory" -- "$HSGSIM" pbm "$CASES/granulation_3zone.toml" --out /dev/full "${small[@]}"
expect 2 '--out "": empty path' -- "$HSGSIM" run "$CASES/granulation_3zone.toml" --out "" "${small[@]}"
expect 2 "--out $OUT/a_file/sub: cannot create the directory" -- "$HSGSIM" run "$CASES/granulation_3zone.toml" --out "$OUT/a_file/sub" "${small[@]}"
[[ $(cat "$OUT/a_file") == "" ]] || fail "a_file was written"

# 3. a bad case creates no directory; a failed check leaves an existing one as it was
expect 2 "unknown key" -- "$HSGSIM" run --out "$OUT/never" --set pbm.time.ennd=3 -q
[[ -e $OUT/never ]] && fail "a rejected case created its output directory"
mkdir -p "$OUT/kept" && echo keep > "$OUT/kept/mine.txt"
expect 2 "unknown key" -- "$HSGSIM" run --out "$OUT/kept" --set pbm.time.ennd=3 -q
[[ $(ls "$OUT/kept") == "mine.txt" ]] || fail "a rejected run touched an existing directory: $(ls "$OUT/kept")"

# 4. the chain's structure is checked before the flow solves
sed 's/^\[pbm.time\]/[[pbm.compartments]]\nname = "x"\nvolume = "1 L"\n\n[pbm.time]/' "$CASES/couette_granulation.toml" > "$OUT/chain_bad.toml"
start=$(date +%s%N)
expect 2 "the compartments come from the flow" -- "$HSGSIM" run "$OUT/chain_bad.toml" --out "$OUT/chain_bad"
ms=$(( ($(date +%s%N) - start) / 1000000 ))
[[ -e $OUT/chain_bad ]] && fail "the rejected chain created its output directory"
[[ $ms -lt 5000 ]] || echo "note: the rejection took $ms ms"
expect 2 "has no [cfd] flow to continue" -- "$HSGSIM" run "$CASES/granulation_3zone.toml" --out "$OUT/r" --restart "$OUT/kept" -q

# 5. a valid case of 100 kB (comments) runs and is stored whole
{ cat "$CASES/granulation_3zone.toml"; for i in $(seq 1 1500); do echo "# padding line $i: a long comment to pass the 64 KiB attribute limit"; done; } > "$OUT/big.toml"
[[ $(stat -c %s "$OUT/big.toml") -gt 65536 ]] || fail "big.toml is not big"
"$HSGSIM" pbm "$OUT/big.toml" --out "$OUT/big" "${small[@]}" || fail "a 100 kB case failed: exit $?"
if /usr/bin/python3 -c 'import h5py' 2>/dev/null; then
  /usr/bin/python3 - "$OUT/big/pbm.h5" "$OUT/big.toml" <<'PY' || fail "pbm.h5 /case differs from the case file"
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    stored = f["case"][()].decode()
assert stored == open(sys.argv[2]).read(), (len(stored),)
PY
  # the case as it ran (the --set overrides applied) is stored beside the file's text
  /usr/bin/python3 - "$OUT/big/pbm.h5" <<'PY' || fail "pbm.h5 /case_effective lacks the --set override"
import sys, h5py, tomllib
with h5py.File(sys.argv[1], "r") as f:
    eff = tomllib.loads(f["case_effective"][()].decode())
assert eff["pbm"]["time"]["end"] == "20 s", eff["pbm"]["time"]
PY
fi
echo "hardening_cli: ok"
