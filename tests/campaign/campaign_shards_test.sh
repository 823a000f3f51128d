#!/usr/bin/env bash
# A small campaign (3 generated terrains, small robot) run locally and as 2 shards, merged: the
# merged report is complete and has the same per-index results as the local run; a merge without
# one shard names the missing indices and exits 2.
#   campaign_shards_test.sh WALK_SIM OUT_DIR SOURCE_DIR
set -euo pipefail
SIM=$1
OUT=$2
SRC=$3
rm -rf "$OUT"
mkdir -p "$OUT"
ARGS=(--robot small --seed 3 --count 3)
"$SIM" campaign "${ARGS[@]}" --jobs 1 --out "$OUT/local" || true   # failures are results here
"$SIM" campaign "${ARGS[@]}" --shard 0/2 --out "$OUT/shard0"
"$SIM" campaign "${ARGS[@]}" --shard 1/2 --out "$OUT/shard1"
"$SIM" campaign-merge "$OUT/shard0" "$OUT/shard1" --out "$OUT/merged" || true
python3 "$SRC/cluster/compare_reports.py" "$OUT/local/report.json" "$OUT/merged/report.json"
set +e
"$SIM" campaign-merge "$OUT/shard0" --out "$OUT/partial" > "$OUT/partial.log"
rc=$?
set -e
cat "$OUT/partial.log"
[ "$rc" -eq 2 ] || { echo "merge of one shard of two exited $rc, not 2"; exit 1; }
grep -q "MISSING 1 index(es): 1 " "$OUT/partial.log" || { echo "the missing index 1 was not named"; exit 1; }
ls "$OUT/merged"/pass_rate_step_height.png "$OUT/merged"/pass_rate_slope.png 2>/dev/null || true
echo "campaign shards test: OK"
