#!/usr/bin/env bash
# Scaling of a campaign over local shards (issue 21): the same campaign walked by 1 worker and by
# 2 workers in parallel (walk-sim campaign --jobs), wall time of each, the speed-up, the peak
# memory per shard (max_rss_kb of the shard reports), and a check that both give identical
# per-index results. Timings on a machine others use are noisy: run it on an idle machine.
#
#   cluster/scaling_bench.sh [WALK_SIM] [CAMPAIGN.yaml] [OUT]
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SIM=${1:-$ROOT/build/clients/walk_sim/walk-sim}
CAMPAIGN=${2:-$ROOT/scenarios/campaigns/scaling_40.yaml}
OUT=${3:-$(mktemp -d /tmp/walk-scaling.XXXXXX)}
run() {  # jobs -> wall seconds
  local t0 t1
  t0=$(date +%s.%N)
  "$SIM" campaign "$CAMPAIGN" --jobs "$1" --out "$OUT/jobs$1" > "$OUT/jobs$1.log" || true
  t1=$(date +%s.%N)
  python3 -c "print(f'{$t1 - $t0:.1f}')"
}
w1=$(run 1)
w2=$(run 2)
python3 "$ROOT/cluster/compare_reports.py" "$OUT/jobs1/report.json" "$OUT/jobs2/report.json"
python3 - "$OUT" "$w1" "$w2" <<'PY'
import json, sys
out, w1, w2 = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
for jobs in (1, 2):
    r = json.load(open(f"{out}/jobs{jobs}/report.json"))
    shards = ", ".join(f"shard {s['shard']['index']}: {s['runs']} runs, {s['wall_s']:.1f} s, {s['max_rss_kb'] / 1024:.0f} MiB"
                       for s in r["shards"])
    print(f"{jobs} worker(s): {w1 if jobs == 1 else w2:.1f} s wall ({shards})")
print(f"speed-up 2 vs 1: {w1 / w2:.2f}x")
PY
