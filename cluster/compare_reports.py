#!/usr/bin/env python3
"""Compare two merged campaign reports (walk-sim campaign-merge): the same campaign (digest), both
complete, and identical per-index results (everything but the timing, the re-run command's output
folder and plots). Exit 0 when identical, 1 with the differing indices listed otherwise.

    python3 cluster/compare_reports.py A/report.json B/report.json
"""
import json
import sys

IGNORED = {"timing", "rerun", "plot"}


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
    differ = sorted(i for i in set(a) | set(b) if a.get(i) != b.get(i))
    for i in differ:
        problems.append(f"index {i}: {json.dumps(a.get(i), sort_keys=True)}\n    vs {json.dumps(b.get(i), sort_keys=True)}")
    if problems:
        print("\n".join(problems))
        sys.exit(1)
    print(f"identical: {len(a)} runs, pass {a_report['pass']['passed']} / {a_report['pass']['runs']}")


if __name__ == "__main__":
    main()
