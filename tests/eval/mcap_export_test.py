#!/usr/bin/python3
"""`tofir export-mcap` (issue 19; docs/ros.md) read back by independent readers from npm:
tests/tools/check_mcap.js decodes every message with @mcap/core, @foxglove/rosmsg and
@foxglove/rosmsg2-serialization and checks it against the folder (topics, counts, stamps,
pixels, CameraInfo, points, TF). Cases:

  run      a 0.4 s closed-loop run of the default scenario (detections included), --gt-images
  dataset  3-frame datasets of tests/data/dataset/small.yaml (two exports are byte-identical) and
           of rig_spec.yaml (a drawn rig pose in every frame)
  errors   a folder that is neither a run nor a dataset, a missing frame folder, a damaged PNG:
           one line naming the file, exit 2, no output file

  mcap_export_test.py --tofir build/app/tofir --out DIR CASE
Exit 77 (ctest SKIP_RETURN_CODE) when node or the npm readers are missing (run, dataset).
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
CHECKER = os.path.join(SOURCE, "tests", "tools", "check_mcap.js")
SKIP = 77
ARGS = None


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def check(cond, message):
    if not cond:
        fail(message)


def tofir(*args, expect=0):
    cmd = [ARGS.tofir] + [str(a) for a in args]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != expect:
        fail("%s exited %d (expected %d): %s" % (" ".join(cmd), r.returncode, expect,
                                                 (r.stderr + r.stdout).strip()[-2000:]))
    return r


def fresh(name):
    path = os.path.join(ARGS.out, name)
    shutil.rmtree(path, ignore_errors=True)
    if os.path.exists(path + ".mcap"):
        os.remove(path + ".mcap")
    return path


def read_back(folder, mcap, *flags):
    if shutil.which("node") is None:
        print("SKIP: node is not installed")
        sys.exit(SKIP)
    r = subprocess.run(["node", CHECKER, "--folder", folder, "--mcap", mcap, *flags],
                       capture_output=True, text=True)
    print(r.stdout.strip())
    if r.returncode == SKIP:
        print("SKIP: " + r.stderr.strip())
        sys.exit(SKIP)
    check(r.returncode == 0, "check_mcap.js on %s: %s" % (mcap, r.stderr.strip()[-3000:]))


def layout_topics():
    """The topics the shipped Foxglove layout names (image, calibration, 3D and raw panels)."""
    with open(os.path.join(SOURCE, "assets", "foxglove", "tofir_layout.json")) as f:
        layout = json.load(f)
    topics = set()
    for panel in layout["configById"].values():
        mode = panel.get("imageMode", {})
        topics.update(t for t in (mode.get("imageTopic"), mode.get("calibrationTopic")) if t)
        topics.update(panel.get("topics", {}))
        if "topicPath" in panel:
            topics.add(panel["topicPath"].split(".")[0])
    panels = set(layout["configById"])
    def leaves(node):
        return {node} if isinstance(node, str) else leaves(node["first"]) | leaves(node["second"])
    check(leaves(layout["layout"]) == panels, "the layout tree and configById name other panels")
    return topics


def case_run():
    run = fresh("run")
    tofir("run", "--out", run, "--duration", 0.4, "--rate", 5, "--no-previews", "--detector",
          "fusion", "--threads", 2)
    out = tofir("export-mcap", run, "--out", run + ".mcap", "--gt-images").stdout
    check("/detector/detections" in out and "/tof/gt/instance" in out and "/odom" in out,
          "the run's export lists no detections, ground-truth images or odometry: " + out)
    read_back(run, run + ".mcap", "--gt-images")
    exported = {line.split()[0] for line in out.splitlines()[1:]}
    missing = layout_topics() - exported
    check(not missing, "the Foxglove layout names topics the export lacks: %s" % sorted(missing))


def case_dataset():
    ds = fresh("dataset")
    tofir("dataset", os.path.join(SOURCE, "tests", "data", "dataset", "small.yaml"), "--frames", 3,
          "--out", ds, "--threads", 2)
    tofir("export-mcap", ds, "--out", ds + ".mcap")
    read_back(ds, ds + ".mcap")
    again = os.path.join(ARGS.out, "dataset_again.mcap")
    tofir("export-mcap", ds, "--out", again)
    with open(ds + ".mcap", "rb") as a, open(again, "rb") as b:
        check(a.read() == b.read(), "two exports of the same dataset differ")
    # A drawn rig height, roll, pitch and yaw per frame: /tf against rig_in_world's rotation.
    rig = fresh("dataset_rig")
    tofir("dataset", os.path.join(SOURCE, "tests", "data", "dataset", "rig_spec.yaml"), "--frames",
          3, "--out", rig, "--threads", 2)
    tofir("export-mcap", rig, "--out", rig + ".mcap")
    read_back(rig, rig + ".mcap")


def expect_error(folder, out, needle):
    r = tofir("export-mcap", folder, "--out", out, expect=2)
    # libpng (through OpenCV's decoder) may print its own "libpng error" line before tofir's.
    lines = [l for l in r.stderr.strip().splitlines() if not l.startswith("libpng error")]
    check(len(lines) == 1 and lines[0].startswith("tofir: error: ") and needle in lines[0],
          "expected one line naming %s, got %r" % (needle, r.stderr))
    folder = os.path.dirname(out)
    left = [f for f in os.listdir(folder) if f.startswith(os.path.basename(out))]
    check(not left, "%s left after an error" % left)


def case_errors():
    root = fresh("errors")
    neither = os.path.join(root, "neither")
    os.makedirs(neither)
    open(os.path.join(neither, "notes.txt"), "w").write("x")
    expect_error(neither, os.path.join(root, "a.mcap"), "neither a tofir run")

    ds = os.path.join(root, "ds")
    tofir("dataset", os.path.join(SOURCE, "tests", "data", "dataset", "small.yaml"), "--frames", 2,
          "--out", ds, "--threads", 2)
    damaged = os.path.join(ds, "frames", "000001", "tof_amplitude.png")
    with open(damaged, "r+b") as f:
        f.truncate(200)
    expect_error(ds, os.path.join(root, "b.mcap"), damaged)
    shutil.rmtree(os.path.join(ds, "frames", "000001"))
    expect_error(ds, os.path.join(root, "c.mcap"), os.path.join("frames", "000001"))


def main():
    global ARGS
    p = argparse.ArgumentParser()
    p.add_argument("--tofir", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("case", choices=["run", "dataset", "errors"])
    ARGS = p.parse_args()
    os.makedirs(ARGS.out, exist_ok=True)
    {"run": case_run, "dataset": case_dataset, "errors": case_errors}[ARGS.case]()
    print("ok")


if __name__ == "__main__":
    main()
