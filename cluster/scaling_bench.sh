#!/usr/bin/env bash
# Scaling of a campaign over local shards (issue 21): the same campaign walked by 1 worker and by
# 2 workers in parallel (walk-sim campaign --jobs), wall time of each, the speed-up, the peak
# memory per shard (max_rss_kb of the shard reports), and a check that both give identical
# per-index results. Timings on a machine others use are noisy: run it on an idle machine (the
# script prints the load average before and after each run; NICE=n runs walk-sim at nice n).
#
#   [NICE=10] cluster/scaling_bench.sh [WALK_SIM] [CAMPAIGN.yaml] [OUT]
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SIM=${1:-$ROOT/build/clients/walk_sim/walk-sim}
CAMPAIGN=${2:-$ROOT/scenarios/campaigns/scaling_40.yaml}
OUT=${3:-$(mktemp -d /tmp/walk-scaling.XXXXXX)}
NICE=${NICE:-0}
run() {  # jobs -> wall seconds
  local t0 t1
  echo "jobs $1: start $(date -u +%H:%M:%S), load average $(cut -d' ' -f1-3 /proc/loadavg)" >&2
  t0=$(date +%s.%N)
  nice -n "$NICE" "$SIM" campaign "$CAMPAIGN" --jobs "$1" --out "$OUT/jobs$1" > "$OUT/jobs$1.log" || true
  t1=$(date +%s.%N)
  echo "jobs $1: end $(date -u +%H:%M:%S), load average $(cut -d' ' -f1-3 /proc/loadavg)" >&2
  python3 -c "print(f'{$t1 - $t0:.1f}')"
}
w1=$(run 1)
w2=$(run 2)
same=0
python3 "$ROOT/cluster/compare_reports.py" "$OUT/jobs1/report.json" "$OUT/jobs2/report.json" || same=$?
printf '%s\n%s\n' "$w1" "$w2" > "$OUT/wall_s.txt"
python3 - "$OUT" "$w1" "$w2" <<'PY'
import json, sys
out, w1, w2 = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
for jobs in (1, 2):
    r = json.load(open(f"{out}/jobs{jobs}/report.json"))
    walk = sum(x["timing"]["walk_s"] for x in r["runs"])
    print(f"{jobs} worker(s): {len(r['runs'])} runs, summed walk time {walk:.1f} s, pass {r['pass']['passed']} / {r['pass']['runs']}")
    shards = ", ".join(f"shard {s['shard']['index']}: {s['runs']} runs, {s['wall_s']:.1f} s, {s['max_rss_kb'] / 1024:.0f} MiB"
                       for s in r["shards"])
    print(f"{jobs} worker(s): {w1 if jobs == 1 else w2:.1f} s wall ({shards})")
print(f"speed-up 2 vs 1: {w1 / w2:.2f}x")
PY
exit $same
