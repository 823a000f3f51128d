#!/usr/bin/env python3
"""Compare two merged campaign reports (walk-sim campaign-merge): the same campaign (digest), both
complete, and identical per-index results (everything but the timing, the re-run command's output
folder and plots). Exit 0 when identical, 1 with the differing indices listed otherwise.

    python3 cluster/compare_reports.py A/report.json B/report.json
"""
import json
import sys

IGNORED = {"timing", "rerun", "plot"}
BUDGET = "within the search budget ("


def same(a, b):
    """Equal runs; a refusal by the footstep search's time budget (0.5 s) names how far the search
    got, which depends on the machine's speed: such refusals are equal when both ran out of it."""
    if a == b:
        return True
    if a is None or b is None or not (a.get("rejected") and b.get("rejected")):
        return False
    if BUDGET not in a.get("summary", "") or BUDGET not in b.get("summary", ""):
        return False
    return {k: v for k, v in a.items() if k != "summary"} == {k: v for k, v in b.items() if k != "summary"}


def runs(path):
    with open(path) as f:
        report = json.load(f)
    return report, {r["index"]: {k: v for k, v in r.items() if k not in IGNORED} for r in report["runs"]}


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    a_report, a = runs(sys.argv[1])
    b_report, b = runs(sys.argv[2])
    problems = []
    if a_report["digest"] != b_report["digest"]:
        problems.append(f"different campaigns: digest {a_report['digest']} vs {b_report['digest']}")
    for name, rep in ((sys.argv[1], a_report), (sys.argv[2], b_report)):
        if not rep["complete"]:
            problems.append(f"{name}: incomplete, missing indices {rep['missing_indices']}")
    differ = sorted(i for i in set(a) | set(b) if not same(a.get(i), b.get(i)))
    for i in differ:
        problems.append(f"index {i}: {json.dumps(a.get(i), sort_keys=True)}\n    vs {json.dumps(b.get(i), sort_keys=True)}")
    if problems:
        print("\n".join(problems))
        sys.exit(1)
    print(f"identical: {len(a)} runs, pass {a_report['pass']['passed']} / {a_report['pass']['runs']}")


if __name__ == "__main__":
    main()
