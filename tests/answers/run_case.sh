#!/usr/bin/env bash
# hsgsim run CASE, then its outputs against the case's answer file (answers.py).
# usage: run_case.sh HSGSIM CASE ANSWERS OUTDIR [bless]
set -euo pipefail
HSGSIM=$1 CASE=$2 ANSWERS=$3 OUT=$4 MODE=${5:-check}
rm -rf "$OUT"
"$HSGSIM" run "$CASE" --out "$OUT" -q
/usr/bin/python3 "$(dirname "$0")/answers.py" "$MODE" "$ANSWERS" "$OUT"
