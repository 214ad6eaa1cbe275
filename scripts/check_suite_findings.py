#!/usr/bin/env python3
"""Compares a `tofir test --json` result with the suite's recorded findings
(assets/tests/findings.json, docs/safety_suite.md): the required criteria each scenario fails
today. A failure the suite finds is a finding, not a CI failure; what fails CI is a change: a
scenario that errors, a criterion that newly fails, or a recorded finding that no longer fails
(then the finding is fixed and the record must say so).

  /usr/bin/python3 scripts/check_suite_findings.py RESULTS.json [--findings FILE] [--record]

--record rewrites the findings file from RESULTS.json (for the scenarios in it).
"""
import argparse
import json
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def failing(results):
    """Per scenario name, its failing required criteria (sorted); None for a run that failed."""
    out = {}
    for s in results["scenarios"]:
        if not s["ran"]:
            out[s["name"]] = None
            continue
        out[s["name"]] = sorted(c["criterion"] for c in s["criteria"]
                                if c["verdict"] == "fail" and not c["optional"])
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("results")
    parser.add_argument("--findings", default=os.path.join(ROOT, "assets", "tests", "findings.json"))
    parser.add_argument("--record", action="store_true")
    args = parser.parse_args()
    with open(args.results) as f:
        now = failing(json.load(f))
    errors = [name for name, crit in now.items() if crit is None]
    if errors:
        sys.exit("check_suite_findings: runs failed: " + ", ".join(errors))
    recorded = {}
    if os.path.exists(args.findings):
        with open(args.findings) as f:
            recorded = json.load(f)["failing"]
    if args.record:
        recorded.update(now)
        with open(args.findings + ".tmp", "w") as f:
            json.dump({"version": 1, "failing": dict(sorted(recorded.items()))}, f, indent=2)
            f.write("\n")
        os.replace(args.findings + ".tmp", args.findings)
        print(f"check_suite_findings: recorded {len(now)} scenarios in {args.findings}")
        return
    changes = []
    for name, crit in sorted(now.items()):
        if name not in recorded:
            changes.append(f"{name}: not in {os.path.basename(args.findings)}")
            continue
        new = sorted(set(crit) - set(recorded[name]))
        fixed = sorted(set(recorded[name]) - set(crit))
        if new:
            changes.append(f"{name}: newly failing {', '.join(new)}")
        if fixed:
            changes.append(f"{name}: no longer failing {', '.join(fixed)} (update the record)")
    if changes:
        print("\n".join(changes))
        sys.exit(f"check_suite_findings: {len(changes)} change(s) against the recorded findings")
    total = sum(len(c) for c in now.values())
    print(f"check_suite_findings: {len(now)} scenarios as recorded ({total} known failing criteria)")


if __name__ == "__main__":
    main()
