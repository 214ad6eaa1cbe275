#!/usr/bin/python3
"""The misregistration and media study (scripts/detector_study.py, docs/range_detector.md
"Misregistration and media") on a tiny configuration, and the time error it models.

- study: three frames per level of mine_people_categories.yaml, two levels per study (translation
  0 / 3 cm, rotation 0 / 2 deg, time 0 / 50 ms, mist clear / 8 m). The CSV columns; a row per
  level, depth camera, detector and category; the AP at zero error and in clear air equal to
  `tofir eval-detector`'s on the same frames; the ToF's shape-only detectors unchanged at every
  calibration and time level (the ToF camera is the rig's first sensor, whose calibration
  calibration_error leaves alone, and a time error moves only the thermal exposure), its images
  byte-identical at the time level; the believed thermal camera off by the level's amount; the
  levels paired (the same ground truth in clear air and mist); the plots valid SVG; a second run
  reuses everything. The Kinect's range models are the ToF's copied (the study's mechanics are
  under test here, not the Kinect's detector).
- time_offset: a person walking 1.5 m/s across the view 7 m ahead, the thermal camera exposing
  0.15 s after the frame time (the study's time level): the person's thermal silhouette is
  displaced by the projection (OpenCV, the true calibration) of 0.225 m along the walking
  direction of labels.json, and the labels are those of the frame time but for the thermal box.
- errors: one-line errors, exit code 2.

  detector_study_test.py --tofir build/app/tofir --out DIR study|time_offset|errors
"""
import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import cv2
import numpy as np

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import detector_study  # noqa: E402
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from script_checks import check, fail  # noqa: E402

SPEC = os.path.join(ROOT, "assets", "datasets", "mine_people_categories.yaml")
TINY = ["--frames", "3", "--translation-cm", "0,3", "--rotation-deg", "0,2", "--time-ms", "0,50",
        "--media", "mist", "--visibility-m", "8"]


def study(tofir, out, models, extra=()):
    return subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "detector_study.py"),
                           "--tofir", tofir, "--out", out, "--models", models] + TINY +
                          list(extra), capture_output=True, text=True)


def models_with_kinect(out):
    """A copy of the shipped models (the Kinect's in structured_light/)."""
    models = os.path.join(out, "models")
    shutil.rmtree(models, ignore_errors=True)
    shutil.copytree(os.path.join(ROOT, "assets", "models"), models)
    if not os.path.isdir(os.path.join(models, "structured_light")):
        fail("assets/models/structured_light is missing (make models)")
    return models


def read_csv(path):
    with open(path) as f:
        reader = csv.DictReader(f)
        return reader.fieldnames, list(reader)


def manifest_files(data):
    with open(os.path.join(data, "manifest.json")) as f:
        return {fr["index"]: fr["files"] for fr in json.load(f)["frames"]}


def case_study(tofir, out):
    models = models_with_kinect(out)
    run_dir = os.path.join(out, "run")
    shutil.rmtree(run_dir, ignore_errors=True)
    first = study(tofir, run_dir, models)
    check(first.returncode == 0, "the study failed: " + first.stderr[-2000:])

    columns, rows = read_csv(os.path.join(run_dir, "results.csv"))
    check(columns == detector_study.RESULT_COLUMNS, f"results.csv columns {columns}")
    acc_columns, accuracy = read_csv(os.path.join(run_dir, "sensor_accuracy.csv"))
    check(acc_columns == detector_study.ACCURACY_COLUMNS, f"sensor_accuracy.csv {acc_columns}")
    levels = {"translation": ["0cm", "3cm"], "rotation": ["0deg", "2deg"],
              "time": ["0ms", "50ms"], "mist": ["clear", "8m"]}
    for s, names in levels.items():
        for level in names:
            cameras = ["tof", "kinect"] if s == "mist" else ["tof"]
            for camera in cameras:
                mine = [r for r in rows if r["study"] == s and r["level"] == level
                        and r["camera"] == camera]
                # 3d and 3d+ir by three layers each, and the fusion; all and easy.
                check(len(mine) == 14, f"{s} {level} {camera}: {len(mine)} rows, expected 14")

    # Zero error and clear air: eval-detector's own numbers on the same frames.
    direct = os.path.join(out, "direct")
    shutil.rmtree(direct, ignore_errors=True)
    subprocess.run([tofir, "eval-detector", "--data", os.path.join(run_dir, "data", "clear"),
                    "--models", models, "--out", direct, "--all-frames"], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(direct, "summary.json")) as f:
        truth = json.load(f)["variants"]
    for s, level in [("translation", "0cm"), ("rotation", "0deg"), ("time", "0ms"),
                     ("mist", "clear")]:
        for r in [r for r in rows if r["study"] == s and r["level"] == level]:
            expected = truth[r["camera"] + " " + r["detector"]]["categories"][r["category"]]
            check(float(r["average_precision"]) == expected["average_precision"],
                  f"{s} {level} {r['camera']} {r['detector']} {r['category']}: AP "
                  f"{r['average_precision']} against eval-detector's "
                  f"{expected['average_precision']}")
            check(int(r["people"]) == expected["people"], "people differ")

    # The ToF's shape-only detectors see nothing of the thermal camera or its calibration.
    for detector in ["3d layer 1", "3d layer 2 paper", "3d layer 2 layered"]:
        for category in ["all", "easy"]:
            aps = {r["average_precision"] for r in rows if r["camera"] == "tof" and
                   r["detector"] == detector and r["category"] == category and
                   r["study"] in ("translation", "rotation", "time")}
            check(len(aps) == 1, f"tof {detector} {category}: AP varies with the calibration "
                                 f"or time error: {aps}")
    clear_files = manifest_files(os.path.join(run_dir, "data", "clear"))
    time_files = manifest_files(os.path.join(run_dir, "data", "time_50ms"))
    for k, files in time_files.items():
        for name, entry in files.items():
            if name.startswith("tof_") or name.startswith("gt/tof_"):
                check(entry["sha256"] == clear_files[k][name]["sha256"],
                      f"frame {k} {name} differs between clear and time_50ms")

    # The believed thermal camera off by the level's amount.
    by_level = {(r["study"], r["level"]): r for r in rows}
    for key, column, amount in [(("translation", "0cm"), "thermal_offset_m", 0.0),
                                (("translation", "3cm"), "thermal_offset_m", 0.03),
                                (("rotation", "0deg"), "thermal_rotation_deg", 0.0),
                                (("rotation", "2deg"), "thermal_rotation_deg", 2.0)]:
        check(abs(float(by_level[key][column]) - amount) < 1e-6,
              f"{key}: {column} {by_level[key][column]}, expected {amount}")

    # Paired levels: the same scenes, so the same ground truth pixels in clear air and mist.
    for camera in ["tof", "kinect"]:
        mine = [a for a in accuracy if a["camera"] == camera]
        check(len(mine) == 2, f"{camera}: {len(mine)} accuracy rows")
        for column in ["frames", "pixels_in_reach", "person_pixels"]:
            check(mine[0][column] == mine[1][column], f"{camera} {column} differs by level")
        for a in mine:
            for column in ["valid_fraction", "person_valid_fraction"]:
                check(0 <= float(a[column]) <= 1, f"{camera} {column} = {a[column]}")

    svgs = [f for f in os.listdir(run_dir) if f.endswith(".svg")]
    check(sorted(svgs) == sorted(["translation_tof.svg", "rotation_tof.svg", "time_tof.svg",
                                  "mist_detectors.svg", "mist_sensors.svg"]), f"plots {svgs}")
    for svg in svgs:
        check(ET.parse(os.path.join(run_dir, svg)).getroot().tag.endswith("svg"), svg)
    with open(os.path.join(run_dir, "summary.md")) as f:
        summary = f.read()
    check(all(f"]({s})" in summary for s in svgs), "summary.md does not show every plot")

    # A second run renders and evaluates nothing again and writes the same results.
    stamps = {}
    for dirpath, _, files in os.walk(os.path.join(run_dir, "eval")):
        for name in files:
            stamps[os.path.join(dirpath, name)] = os.stat(os.path.join(dirpath, name)).st_mtime_ns
    with open(os.path.join(run_dir, "results.csv")) as f:
        before = f.read()
    second = study(tofir, run_dir, models)
    check(second.returncode == 0, "the second run failed: " + second.stderr[-2000:])
    check("rendering" not in second.stderr and "evaluating" not in second.stderr,
          "the second run rendered or evaluated again: " + second.stderr)
    for path, mtime in stamps.items():
        check(os.stat(path).st_mtime_ns == mtime, f"{path} rewritten")
    with open(os.path.join(run_dir, "results.csv")) as f:
        check(f.read() == before, "results.csv differs on the second run")

    # Another --frames into the same folder is refused, not mixed in.
    third = study(tofir, run_dir, models, ["--frames", "2"])
    check(third.returncode == 2 and "holds another dataset" in third.stderr,
          f"--frames 2 into the same folder: exit {third.returncode}: {third.stderr}")
    print("ok")


def head_and_shoulders(frame, instance_id):
    """Centroid of the top 30 % of the person's thermal silhouette: the legs swing and the lower
    body may be partly hidden (it is in this frame: visible fraction 0.93), the head and shoulders
    move with the body."""
    instance = cv2.imread(os.path.join(frame, "gt", "thermal_instance.png"), cv2.IMREAD_UNCHANGED)
    v, u = np.nonzero(instance == instance_id)
    check(u.size > 100, f"{frame}: the person covers {u.size} thermal pixels")
    top = v < v.min() + 0.3 * (v.max() - v.min())
    return np.array([u[top].mean(), v[top].mean()])


def case_time_offset(tofir, out):
    spec = detector_study.load_spec(SPEC)
    spec["world_seeds"] = [201]
    spec["people"] = {"count": 1, "ahead_m": 7.0, "lateral_m": 0.0, "heading_deg": 90.0,
                      "height_m": 1.75, "speed_mps": 1.5, "gait_time_s": 0.5, "pose": "walking",
                      "clothing": "overalls", "carrying": "none", "hard_hat_probability": 1.0}
    delta_s = 0.15
    frames = {}
    for name, level in [("at_0", detector_study.with_time_error(spec, 0.0)),
                        ("at_delta", detector_study.with_time_error(spec, delta_s))]:
        path = detector_study.write_spec(out, name, level, SPEC)
        data = os.path.join(out, name)
        shutil.rmtree(data, ignore_errors=True)
        subprocess.run([tofir, "dataset", path, "--frames", "1", "--sensors", "thermal", "--out",
                        data], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        frames[name] = os.path.join(data, "frames", "000000")
    labels = {}
    for name, frame in frames.items():
        with open(os.path.join(frame, "labels.json")) as f:
            labels[name] = json.load(f)
        x, y, w, h = labels[name]["people"][0]["sensors"]["thermal"]["box_xywh_px"]
        check(x > 0 and y > 0 and x + w < 320 and y + h < 240,
              f"{name}: the person's thermal box {x, y, w, h} touches the image border")
        # The 2D box labels the thermal image, so it moves with the exposure, and the frame's
        # conditions record when the thermal camera exposed; the rest is the frame time's.
        del labels[name]["people"][0]["sensors"]["thermal"]
        exposure = labels[name]["conditions"]["sensors"].pop("thermal")["exposure_start_s"]
        expected = labels[name]["time_s"] + (delta_s if name == "at_delta" else 0.0)
        check(abs(exposure - expected) < 1e-9,
              f"{name}: the thermal exposure starts at {exposure} s, expected {expected} s")
    check(labels["at_0"] == labels["at_delta"], "labels.json differs beyond the thermal box")
    person = labels["at_0"]["people"][0]
    check(person["pose"] == "walking", "the person should walk")

    # Expected: the box centre and the centre moved v * delta along the body's x axis (the
    # walking direction), both projected through the true thermal calibration.
    R, t = detector_study.read_calibration(os.path.join(frames["at_0"], "calibration.yaml"),
                                           "true", "thermal")
    fs = cv2.FileStorage(os.path.join(frames["at_0"], "calibration.yaml"),
                         cv2.FILE_STORAGE_READ)
    K = fs.getNode("true").getNode("thermal").getNode("K").mat()
    dist = fs.getNode("true").getNode("thermal").getNode("distortion").mat()
    centre = np.array(person["box3d_rig"]["center_m"])
    yaw = np.radians(person["box3d_rig"]["yaw_deg"])
    moved = centre + 1.5 * delta_s * np.array([np.cos(yaw), np.sin(yaw), 0.0])
    rvec, _ = cv2.Rodrigues(R.T)
    pixels, _ = cv2.projectPoints(np.array([centre, moved]), rvec, -R.T @ t, K, dist)
    expected = pixels[1, 0] - pixels[0, 0]
    measured = (head_and_shoulders(frames["at_delta"], person["instance_id"]) -
                head_and_shoulders(frames["at_0"], person["instance_id"]))
    print(f"thermal silhouette shift {measured.round(2)} px, projected {expected.round(2)} px")
    check(abs(expected[0]) > 10, f"the test's walk should cross the view: {expected}")
    # Within 5 % across; up and down the gait's bob of a few centimetres (3 px is 3 cm at 7 m).
    check(abs(measured[0] - expected[0]) < 0.05 * abs(expected[0]),
          f"horizontal shift {measured[0]:.2f} px, expected {expected[0]:.2f}")
    check(abs(measured[1] - expected[1]) < 3.0,
          f"vertical shift {measured[1]:.2f} px, expected {expected[1]:.2f}")
    print("ok")


def case_errors(tofir, out):
    models = os.path.join(ROOT, "assets", "models")
    cases = [(["--media", "fog"], "--media: unknown medium 'fog'"),
             (["--studies", "media,noise"], "--studies: unknown study 'noise'"),
             (["--translation-cm", "1,a"], "--translation-cm must be comma-separated numbers"),
             (["--spec", os.path.join(out, "missing.yaml")], "cannot read the dataset spec"),
             (["--cameras", "lidar"], "--cameras: 'lidar' is not a depth camera of the rig"),
             (["--tofir", os.path.join(out, "no_tofir")], "not found; build it")]
    for extra, message in cases:
        args = [sys.executable, os.path.join(ROOT, "scripts", "detector_study.py"), "--tofir",
                tofir, "--out", os.path.join(out, "errors"), "--models", models] + extra
        r = subprocess.run(args, capture_output=True, text=True)
        lines = r.stderr.strip().splitlines()
        check(r.returncode == 2 and len(lines) == 1 and message in lines[0],
              f"{extra}: exit {r.returncode}, stderr {r.stderr!r}")
    print("ok")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--tofir", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("case", choices=["study", "time_offset", "errors"])
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    os.environ.setdefault("TOFIR_ASSETS", os.path.join(ROOT, "assets"))
    {"study": case_study, "time_offset": case_time_offset, "errors": case_errors}[args.case](
        os.path.abspath(args.tofir), os.path.abspath(args.out))


if __name__ == "__main__":
    main()
