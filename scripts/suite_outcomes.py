#!/usr/bin/env python3
"""The safety suite's outcome grid (docs/safety_suite.md) from `tofir test --json` results: per
medium, one row per case and one column per vehicle speed, each cell the relative impact speed
in km/h, "stop N m" (stopped N m short, from the run's events.json) or "pass", and how many
scenarios pass. Several result files (e.g. one per scenario) are read together.

  /usr/bin/python3 scripts/suite_outcomes.py RESULTS.json... [--merge OUT.json]

--merge also writes the scenarios of all the files as one results file (for
scripts/check_suite_findings.py).
"""
import argparse
import json
import os
import re
import sys

KMH_PER_MPS = 3.6


def scenarios(paths):
    out = []
    for path in paths:
        with open(path) as f:
            out.extend(json.load(f)["scenarios"])
    return sorted(out, key=lambda s: s["name"])


def cell(s):
    """What happened in one scenario."""
    if not s["ran"]:
        return "error"
    if s["passed"]:
        return "pass"
    criteria = {c["criterion"]: c for c in s["criteria"]}
    impact = criteria.get("impact_speed_mps", {}).get("value")
    if impact:
        return f"{impact * KMH_PER_MPS:.1f}"
    events = os.path.join(s["run_dir"], "events.json")
    margin = None
    if os.path.exists(events):
        with open(events) as f:
            margin = json.load(f)["vehicle"].get("stop_margin_m")
    failed = ", ".join(c["criterion"] for c in s["criteria"]
                       if c["verdict"] == "fail" and not c["optional"])
    stop = f"stop {margin:.1f} m" if margin is not None else "no contact"
    return f"{stop} ({failed})" if failed else stop


def grid(found):
    """{medium: {case: {speed: cell}}} from scenario names <case>_<medium>_v<speed>."""
    table = {}
    for s in found:
        m = re.fullmatch(r"(.+)_(clear|mist|dust)_v(\d+)", s["name"])
        if not m:
            sys.exit(f"suite_outcomes: {s['name']}: not a suite scenario name")
        case, medium, speed = m.group(1), m.group(2), int(m.group(3))
        table.setdefault(medium, {}).setdefault(case, {})[speed] = cell(s)
    return table


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("results", nargs="+")
    parser.add_argument("--merge")
    args = parser.parse_args()
    found = scenarios(args.results)
    if args.merge:
        with open(args.merge + ".tmp", "w") as f:
            json.dump({"version": 1, "passed": all(s["passed"] for s in found),
                       "scenarios": found}, f, indent=1)
            f.write("\n")
        os.replace(args.merge + ".tmp", args.merge)
    for medium, cases in grid(found).items():
        speeds = sorted({v for c in cases.values() for v in c})
        passed = sum(1 for s in found if f"_{medium}_v" in s["name"] and s["passed"])
        total = sum(len(c) for c in cases.values())
        print(f"\n{medium}: {passed} of {total} pass; impact km/h, or stop distance\n")
        print("| case | " + " | ".join(f"{v} m/s" for v in speeds) + " |")
        print("|---" * (len(speeds) + 1) + "|")
        for case in sorted(cases):
            print(f"| `{case}` | " + " | ".join(cases[case].get(v, "—") for v in speeds) + " |")


if __name__ == "__main__":
    main()
