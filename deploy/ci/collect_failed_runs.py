#!/usr/bin/env python3
"""Copies the run folders (and logs) of the scenarios that did not pass a `tofir test` run into
one folder for the CI artifacts (deploy/ci/, docs/deploy.md "Continuous integration").

    collect_failed_runs.py results.json failed-runs

results.json is `tofir test --json` (docs/testing.md); a scenario's run_dir is copied below the
output folder under the same relative path, with its .log beside it. Standard library only.
"""
import json
import os
import shutil
import sys


def main(results_file, out):
    with open(results_file, encoding="utf-8") as f:
        results = json.load(f)
    os.makedirs(out, exist_ok=True)
    copied = 0
    for scenario in results["scenarios"]:
        if scenario["passed"]:
            continue
        run_dir = os.path.normpath(scenario["run_dir"])
        target = os.path.join(out, run_dir.lstrip(os.sep))
        if os.path.isdir(run_dir):
            shutil.copytree(run_dir, target, dirs_exist_ok=True)
        if os.path.isfile(run_dir + ".log"):
            os.makedirs(os.path.dirname(target), exist_ok=True)
            shutil.copy2(run_dir + ".log", target + ".log")
        copied += 1
    print(f"collect_failed_runs: {copied} scenario(s) did not pass; their runs are in {out}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: collect_failed_runs.py RESULTS_JSON OUT_DIR")
    main(sys.argv[1], sys.argv[2])
