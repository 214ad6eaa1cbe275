#!/usr/bin/python3
"""Misregistration and media study of the person detectors (issue 17, docs/range_detector.md).

From one dataset spec (default assets/datasets/mine_people_categories.yaml) the study writes a
spec per level into OUT/specs/ (the frame seed unchanged, so every level renders the same
scenes: paired), renders them with `tofir dataset`, scores them with `tofir eval-detector
--all-frames` and collects the AP (people `all` and `easy`) and the median localisation error
into OUT/results.csv, the depth cameras' own accuracy in media into OUT/sensor_accuracy.csv,
gnuplot SVG plots and OUT/summary.md. Three studies:

- calibration: the believed calibration of the cameras after the first (the ToF camera) moved
  by `calibration_error.translation_m` (along --translation-axis) or turned by
  `calibration_error.rotation_deg` (component --rotation-axis). The images do not change, so the
  clear dataset is rendered once and each level's believed calibration (calibration.yaml of a
  one-frame dataset of the level's spec) replaces the frames' with `eval-detector
  --calibration`.
- time: the thermal camera really exposes delta after the ToF camera (`time_offset_s: delta`)
  while the calibration believes it simultaneous (`calibration_error.time_s: -delta`): the
  detector pairs frames delta apart without knowing it.
- media: homogeneous mist or dust of each visibility in every frame, for every depth camera.

Everything is reused when run again (datasets by their spec's SHA-256, frames and sensors,
evaluations by their inputs); an interrupted dataset is resumed.

  scripts/detector_study.py --out /work/study_data/misregistration_media [--frames 50]
"""
import argparse
import csv
import hashlib
import io
import json
import os
import shutil
import subprocess
import sys

import cv2
import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, ".."))
THERMAL = "thermal"  # the thermal camera's rig name that eval-detector reads
PERSON_ID = 1000  # docs/dataset.md "Instance ids": people are 1000 + their index
AXES = {"x": 0, "y": 1, "z": 2, "roll": 0, "pitch": 1, "yaw": 2}
# Every variant in the error plots (one camera); in the media plots (two cameras) the first
# layer (no second-layer training behind it) and the paper's two-layer detector, with and without
# infrared, and the fusion. results.csv holds every variant.
VARIANTS = ["3d layer 1", "3d layer 2 paper", "3d layer 2 layered", "3d+ir layer 1",
            "3d+ir layer 2 paper", "3d+ir layer 2 layered", "thermal roi + depth (fusion)"]
PLOTTED = ["3d layer 1", "3d+ir layer 1", "3d layer 2 paper", "3d+ir layer 2 paper",
           "thermal roi + depth (fusion)"]
CATEGORIES = ["all", "easy"]
RESULT_COLUMNS = [
    "study", "level", "x", "camera", "detector", "category", "people", "average_precision",
    "log_average_miss_rate", "max_recall", "median_error_0_5_m", "matches_0_5_m",
    "median_error_5_10_m", "matches_5_10_m", "thermal_offset_m", "thermal_rotation_deg"]
ACCURACY_COLUMNS = [
    "medium", "visibility_m", "camera", "frames", "pixels_in_reach", "valid_fraction",
    "median_abs_error_mm", "person_pixels", "person_valid_fraction",
    "person_median_error_mm", "person_median_abs_error_mm"]


class StudyError(Exception):
    pass


def progress(message):
    print("detector_study: " + message, file=sys.stderr, flush=True)


def sha256_file(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def sha256_tree(folder):
    h = hashlib.sha256()
    for dirpath, dirnames, filenames in os.walk(folder):
        dirnames.sort()
        for name in sorted(filenames):
            path = os.path.join(dirpath, name)
            h.update(os.path.relpath(path, folder).encode() + b"\0" + sha256_file(path).encode())
    return h.hexdigest()


def write_atomic(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def parse_list(text, option):
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise StudyError(f"{option} must be comma-separated numbers, got '{text}'")


# ---- specs -------------------------------------------------------------------------------------

def load_spec(path):
    """The spec with its base inlined (the per-level specs live in another folder)."""
    try:
        with open(path) as f:
            spec = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise StudyError(f"{path}: cannot read the dataset spec: {e}")
    if not isinstance(spec, dict) or "base" not in spec:
        raise StudyError(f"{path}: not a dataset spec (a YAML map with a 'base' key)")
    if isinstance(spec["base"], str):
        base_path = os.path.join(os.path.dirname(os.path.abspath(path)), spec["base"])
        try:
            with open(base_path) as f:
                spec["base"] = yaml.safe_load(f)
        except (OSError, yaml.YAMLError) as e:
            raise StudyError(f"{path}: base {spec['base']}: {e}")
    base = spec["base"]
    if "calibration_error" in base:
        raise StudyError(f"{path}: base.calibration_error: the study sets it itself; remove it")
    sensors = base.get("rig", {}).get("sensors", [])
    if not any(s.get("name") == THERMAL for s in sensors):
        raise StudyError(f"{path}: base.rig.sensors: no sensor named '{THERMAL}'")
    return spec


def sensor_type(model):
    path = os.path.join(os.environ.get("TOFIR_ASSETS", os.path.join(ROOT, "assets")), "sensors",
                        model + ".yaml")
    with open(path) as f:
        return yaml.safe_load(f)["type"]


def depth_cameras(spec):
    """The rig's depth cameras: name -> tof | structured_light."""
    out = {}
    for s in spec["base"]["rig"]["sensors"]:
        kind = sensor_type(s["model"])
        if kind in ("tof", "structured_light"):
            out[s["name"]] = kind
    return out


def clear_air(spec):
    level = json.loads(json.dumps(spec))
    level.pop("media", None)
    level["base"].pop("media", None)
    return level


def with_calibration_error(spec, key, vector):
    level = clear_air(spec)
    level["base"]["calibration_error"] = {key: vector}
    return level


def with_time_error(spec, delta_s):
    level = clear_air(spec)
    for s in level["base"]["rig"]["sensors"]:
        if s["name"] == THERMAL:
            s["time_offset_s"] = s.get("time_offset_s", 0.0) + delta_s
    if delta_s != 0:
        level["base"]["calibration_error"] = {"time_s": -delta_s}
    return level


def with_medium(spec, medium, visibility_m):
    level = clear_air(spec)
    level["media"] = {"probability": 1, "type": medium, "visibility_m": visibility_m,
                      "local_probability": 0}
    return level


def write_spec(out, name, spec, source):
    path = os.path.join(out, "specs", name + ".yaml")
    # The spec's name only: a folder's datasets stay reusable from another checkout.
    text = f"# Written by scripts/detector_study.py from {os.path.basename(source)}: level {name}.\n"
    text += yaml.safe_dump(spec, sort_keys=False)
    if not os.path.exists(path) or open(path).read() != text:
        write_atomic(path, text)
    return path


# ---- running tofir ---------------------------------------------------------------------------

class Tofir:
    def __init__(self, binary, log_dir):
        if not os.access(binary, os.X_OK):
            raise StudyError(f"{binary} not found; build it (cmake --build build --target tofir) "
                             "or give --tofir")
        self.binary = binary
        self.log_dir = log_dir

    def run(self, args, log_name):
        """Runs tofir (its progress on our stderr), its stdout into OUT/logs/<log_name>."""
        os.makedirs(self.log_dir, exist_ok=True)
        result = subprocess.run([self.binary] + args, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        write_atomic(os.path.join(self.log_dir, log_name), result.stdout)
        if result.returncode != 0:
            lines = [l for l in result.stderr.splitlines() if "error" in l] or \
                result.stderr.splitlines()[-3:]
            raise StudyError(f"tofir {args[0]} failed (exit {result.returncode}): " +
                             " | ".join(lines))


def dataset(tofir, spec_path, folder, frames, sensors):
    """Renders (or reuses, or resumes) the dataset of a level's spec."""
    manifest = os.path.join(folder, "manifest.json")
    if os.path.exists(manifest):
        with open(manifest) as f:
            m = json.load(f)
        same = ((m.get("spec") or {}).get("sha256") == sha256_file(spec_path) and
                m.get("frames_total") == frames and m.get("sensors") == sensors)
        if not same:
            raise StudyError(f"{folder} holds another dataset (its spec, --frames or sensors "
                             "differ from this run's); remove it or choose another --out")
        return folder
    args = ["dataset", spec_path, "--frames", str(frames), "--out", folder,
            "--sensors", ",".join(sensors)]
    if os.path.isdir(folder) and os.listdir(folder):
        args.append("--resume")
    progress(f"rendering {frames} frames of {os.path.basename(spec_path)} "
             f"({','.join(sensors)})")
    tofir.run(args, os.path.basename(folder) + ".dataset.json")
    return folder


def evaluate(tofir, out, name, data, models, cameras, calibration=None):
    """eval-detector --all-frames on one dataset (reused when its inputs are unchanged)."""
    folder = os.path.join(out, "eval", name)
    inputs = {"data": sha256_file(os.path.join(data, "manifest.json")),
              "models": sha256_tree(models), "cameras": cameras,
              "calibration": sha256_file(calibration) if calibration else None}
    stamp = os.path.join(folder, "inputs.json")
    summary = os.path.join(folder, "summary.json")
    if os.path.exists(stamp) and os.path.exists(summary):
        with open(stamp) as f:
            if json.load(f) == inputs:
                with open(summary) as g:
                    return json.load(g)
    progress(f"evaluating {name} ({', '.join(cameras)})")
    args = ["eval-detector", "--data", data, "--models", models, "--out", folder, "--all-frames"]
    for c in cameras:
        args += ["--depth-sensor", c]
    if calibration:
        args += ["--calibration", calibration]
    tofir.run(args, name + ".eval.json")
    write_atomic(stamp, json.dumps(inputs, indent=1) + "\n")
    with open(summary) as f:
        return json.load(f)


def kinect_models(tofir, args, out, models, cameras):
    """The models folder to evaluate with: MODELS, or a copy with Kinect models trained here."""
    kinects = [c for c, kind in cameras.items() if kind == "structured_light"]
    shipped = os.path.join(models, "structured_light", "range_shape.yml.gz")
    if not kinects or os.path.exists(shipped):
        return models
    if not args.train_kinect:
        raise StudyError(f"{models} has no Kinect range models (structured_light/): give "
                         "--train-kinect SPEC to train them here, train them with tofir "
                         "train-range --depth-sensor kinect, or leave the Kinect out with "
                         "--cameras")
    trained = os.path.join(out, "models")
    target = os.path.join(trained, "structured_light")
    stamp = os.path.join(out, "models.inputs.json")
    inputs = {"spec": sha256_file(args.train_kinect), "frames": args.train_frames,
              "models": sha256_tree(models)}
    if os.path.exists(stamp):
        with open(stamp) as f:
            if json.load(f) != inputs:
                raise StudyError(f"{trained} was trained from another --train-kinect spec, "
                                 "--train-frames or MODELS; remove it and "
                                 f"{os.path.join(out, 'data', 'kinect_training')}, or choose "
                                 "another --out")
        return trained
    data = dataset(tofir, os.path.abspath(args.train_kinect), os.path.join(out, "data",
                   "kinect_training"), args.train_frames, [kinects[0], THERMAL])
    shutil.rmtree(trained, ignore_errors=True)
    shutil.copytree(models, trained)
    progress(f"training the Kinect range models into {target}")
    tofir.run(["train-range", "--data", data, "--depth-sensor", kinects[0], "--out",
               target], "kinect_training.train.json")
    write_atomic(stamp, json.dumps(inputs, indent=1) + "\n")
    return trained


# ---- what the levels give ----------------------------------------------------------------------

def read_calibration(path, which, sensor):
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_READ)
    node = fs.getNode(which).getNode(sensor)
    return node.getNode("R").mat(), node.getNode("t").mat().ravel()


def thermal_misregistration(calibration):
    """Believed against true thermal camera: offset (m), rotation angle (deg), rig-frame axis."""
    if calibration is None:
        return 0.0, 0.0, [0.0, 0.0, 0.0]
    R_true, t_true = read_calibration(calibration, "true", THERMAL)
    R_bel, t_bel = read_calibration(calibration, "believed", THERMAL)
    rotation, _ = cv2.Rodrigues(R_bel @ R_true.T)  # in the rig frame
    angle = float(np.degrees(np.linalg.norm(rotation)))
    axis = (rotation.ravel() / np.linalg.norm(rotation)).round(3).tolist() if angle else [0] * 3
    return float(np.linalg.norm(t_bel - t_true)), angle, axis


def error_bin(entry, from_m):
    for b in entry["error_by_range"]:
        if b["from_m"] == from_m:
            return b["median_error_m"], b["matches"]
    return None, 0


def result_rows(study, level, x, summary, cameras, calibration):
    offset, angle, _ = thermal_misregistration(calibration)
    rows = []
    for name, v in sorted(summary["variants"].items()):
        if v["depth_sensor"] not in cameras:
            continue
        for category in CATEGORIES:
            c = v["categories"][category]
            e05, n05 = error_bin(c, 0.0)
            e510, n510 = error_bin(c, 5.0)
            rows.append({"study": study, "level": level, "x": x, "camera": v["depth_sensor"],
                         "detector": v["detector"], "category": category,
                         "people": c["people"], "average_precision": c["average_precision"],
                         "log_average_miss_rate": c["log_average_miss_rate"],
                         "max_recall": c["max_recall"], "median_error_0_5_m": e05,
                         "matches_0_5_m": n05, "median_error_5_10_m": e510,
                         "matches_5_10_m": n510, "thermal_offset_m": round(offset, 6),
                         "thermal_rotation_deg": round(angle, 6)})
    return rows


def read_png(path):
    image = cv2.imread(path, cv2.IMREAD_UNCHANGED)
    if image is None:
        raise StudyError(f"{path}: cannot read")
    return image


def sensor_accuracy(data, camera, kind, reach_m):
    """The depth camera's valid pixels and depth error against the ground truth, over the
    pixels whose true surface lies within its reach (z depth for a Kinect, the radial distance
    of a ToF camera's unambiguous range), and over the people's pixels among them."""
    frames = sorted(os.listdir(os.path.join(data, "frames")))
    measured_all, valid_all, error_all = 0, 0, []
    person_all, person_valid, person_error = 0, 0, []
    for k in frames:
        d = os.path.join(data, "frames", k)
        depth = read_png(os.path.join(d, camera + "_depth_mm.png")).astype(float)
        true_z = read_png(os.path.join(d, "gt", camera + "_depth_mm.png")).astype(float)
        true_r = read_png(os.path.join(d, "gt", camera + "_distance_mm.png")).astype(float)
        instance = read_png(os.path.join(d, "gt", camera + "_instance.png"))
        with open(os.path.join(d, "labels.json")) as f:
            people = len(json.load(f)["people"])
        reach = (true_r if kind == "tof" else true_z) < reach_m * 1000
        in_reach = (true_z > 0) & reach
        valid = in_reach & (depth > 0)
        person = in_reach & (instance >= PERSON_ID) & (instance < PERSON_ID + people)
        measured_all += int(in_reach.sum())
        valid_all += int(valid.sum())
        error_all.append(np.abs(depth[valid] - true_z[valid]))
        person_all += int(person.sum())
        person_valid += int((person & valid).sum())
        person_error.append(depth[person & valid] - true_z[person & valid])
    error_all = np.concatenate(error_all)
    person_error = np.concatenate(person_error)

    def median(a):
        return round(float(np.median(a)), 2) if a.size else None

    return {"camera": camera, "frames": len(frames), "pixels_in_reach": measured_all,
            "valid_fraction": round(valid_all / measured_all, 5) if measured_all else None,
            "median_abs_error_mm": median(error_all), "person_pixels": person_all,
            "person_valid_fraction": round(person_valid / person_all, 5) if person_all else None,
            "person_median_error_mm": median(person_error),
            "person_median_abs_error_mm": median(np.abs(person_error))}


def cached_accuracy(out, data, camera, kind, reach_m):
    path = os.path.join(out, "accuracy", f"{os.path.basename(data)}_{camera}.json")
    key = sha256_file(os.path.join(data, "manifest.json"))
    if os.path.exists(path):
        with open(path) as f:
            cached = json.load(f)
        if cached.get("manifest") == key:
            return cached["accuracy"]
    result = sensor_accuracy(data, camera, kind, reach_m)
    write_atomic(path, json.dumps({"manifest": key, "accuracy": result}, indent=1) + "\n")
    return result


# ---- the studies -------------------------------------------------------------------------------

def calibration_study(tofir, args, out, spec, models, clear):
    rows = []
    axis_t, axis_r = AXES[args.translation_axis], AXES[args.rotation_axis]
    levels = [("translation", f"{v:g}cm", v, "translation_m", axis_t, v / 100.0)
              for v in args.translation_cm]
    levels += [("rotation", f"{v:g}deg", v, "rotation_deg", axis_r, v) for v in args.rotation_deg]
    for study, label, x, key, axis, amount in levels:
        vector = [0.0, 0.0, 0.0]
        vector[axis] = amount
        name = f"{study}_{label}"
        path = write_spec(out, name, with_calibration_error(spec, key, vector), args.spec)
        one = dataset(tofir, path, os.path.join(out, "calibrations", name), 1, [THERMAL])
        calibration = os.path.join(one, "calibration.yaml")
        summary = evaluate(tofir, out, name, clear, models, [args.calibration_camera],
                           calibration)
        rows += result_rows(study, label, x, summary, [args.calibration_camera], calibration)
    return rows


def time_study(tofir, args, out, spec, models, clear):
    rows = []
    camera = args.calibration_camera
    for ms in args.time_ms:
        label = f"{ms:g}ms"
        if ms == 0:
            data = clear
        else:
            path = write_spec(out, "time_" + label, with_time_error(spec, ms / 1000.0), args.spec)
            data = dataset(tofir, path, os.path.join(out, "data", "time_" + label), args.frames,
                           [camera, THERMAL])
        summary = evaluate(tofir, out, "time_" + label, data, models, [camera])
        rows += result_rows("time", label, ms, summary, [camera], None)
    return rows


def media_study(tofir, args, out, spec, models, clear, cameras, sensors):
    rows, accuracy = [], []
    clear_summary = evaluate(tofir, out, "clear", clear, models, list(cameras))
    for medium in args.media:
        levels = [("clear", None, clear, clear_summary)]
        for v in args.visibility_m:
            name = f"{medium}_{v:g}m"
            path = write_spec(out, name, with_medium(spec, medium, v), args.spec)
            data = dataset(tofir, path, os.path.join(out, "data", name), args.frames, sensors)
            levels.append((f"{v:g}m", v, data, evaluate(tofir, out, name, data, models,
                                                         list(cameras))))
        for label, v, data, summary in levels:
            rows += result_rows(medium, label, v if v else "", summary, list(cameras), None)
            for camera, kind in cameras.items():
                reach = summary["depth_sensors"][camera]["reach_m"]
                a = cached_accuracy(out, data, camera, kind, reach)
                accuracy.append(dict(a, medium=medium, visibility_m=v if v else ""))
    return rows, accuracy


def write_csv(path, columns, rows):
    text = io.StringIO()
    w = csv.DictWriter(text, fieldnames=columns, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({c: ("" if r.get(c) is None else r.get(c)) for c in columns})
    write_atomic(path, text.getvalue())


# ---- plots and summary -------------------------------------------------------------------------

def quoted(text):
    """A gnuplot string literal."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def gnuplot(out, stem, panels, xlabel, logx=False, xtics=None):
    """panels: [(ylabel, [(title, [(x, y)], dashed, colour)][, "logy"])] side by side; writes
    OUT/<stem>.svg (colour: gnuplot's line colour index)."""
    data_dir = os.path.join(out, "plots")
    os.makedirs(data_dir, exist_ok=True)
    height = 340 + 18 * max(len(series) for _, series, *_ in panels)  # the key below
    gp = [f"set terminal svg size {520 * len(panels) + 260},{height} dynamic noenhanced font 'sans,11'",
          f"set output {quoted(os.path.join(out, stem + '.svg'))}",
          f"set multiplot layout 1,{len(panels)}", "set grid", f"set xlabel {quoted(xlabel)}",
          "set key below"]
    if logx:
        gp.append("set logscale x")
    if xtics:
        gp.append(f"set xrange [{xtics[0][1] / 1.3}:{xtics[-1][1] * 1.3}]")
        gp.append("set xtics (" + ", ".join(f"{quoted(t)} {x}" for t, x in xtics) + ")")
    for p, (ylabel, series, *logy) in enumerate(panels):
        gp.append(f"set ylabel {quoted(ylabel)}")
        gp += ["set logscale y", "set yrange [*:*]"] if logy else ["unset logscale y",
                                                                   "set yrange [0:*]"]
        plots = []
        for s, (title, points, dashed, colour) in enumerate(series):
            path = os.path.join(data_dir, f"{stem}_{p}_{s}.dat")
            with open(path, "w") as f:
                for x, y in points:
                    f.write(f"{x} {'NaN' if y is None else y}\n")
            plots.append(f"{quoted(path)} using 1:2 with linespoints lw 2 pt 7 ps 0.6 "
                         f"lc {colour} dt {2 if dashed else 1} title {quoted(title)}")
        gp.append("plot " + ", ".join(plots))
    gp.append("unset multiplot")
    script = os.path.join(data_dir, stem + ".gp")
    write_atomic(script, "\n".join(gp) + "\n")
    if subprocess.run(["gnuplot", script], stderr=subprocess.DEVNULL).returncode != 0:
        progress(f"gnuplot failed on {script}; {stem}.svg not written")
        return None
    return stem + ".svg"


def number(v):
    return None if v in ("", None) else float(v)


def series_of(rows, camera, detector, category, metric, x_of):
    pts = [(x_of(r), number(r[metric])) for r in rows if r["camera"] == camera
           and r["detector"] == detector and r["category"] == category]
    return sorted(pts)


def plot_errors(out, rows, study, xlabel, camera):
    mine = [r for r in rows if r["study"] == study]
    if not mine:
        return []
    panels = []
    for category in CATEGORIES:
        panels.append((f"AP ({category} people)",
                       [(d, series_of(mine, camera, d, category, "average_precision",
                                      lambda r: float(r["x"])), False, i + 1)
                        for i, d in enumerate(VARIANTS)]))
    panels.append(("median localisation error 0-5 m (m), all people",
                   [(d, series_of(mine, camera, d, "all", "median_error_0_5_m",
                                  lambda r: float(r["x"])), False, i + 1)
                    for i, d in enumerate(VARIANTS)]))
    return [gnuplot(out, f"{study}_{camera}", panels, xlabel)]


def plot_media(out, rows, accuracy, medium, cameras, visibilities):
    mine = [r for r in rows if r["study"] == medium]
    clear_x = 2 * max(visibilities)
    x_of = lambda r: clear_x if r["x"] in ("", None) else float(r["x"])  # noqa: E731
    xtics = [(f"{v:g}", v) for v in sorted(visibilities)] + [("clear", clear_x)]
    panels = []
    for category, metric, ylabel in [("all", "average_precision", "AP (all people)"),
                                     ("easy", "average_precision", "AP (easy people)"),
                                     ("all", "median_error_0_5_m",
                                      "median localisation error 0-5 m (m)")]:
        series = []
        for ci, camera in enumerate(cameras):
            for i, d in enumerate(PLOTTED):
                series.append((f"{camera} {d}", series_of(mine, camera, d, category, metric, x_of),
                               ci == 1, i + 1))
        panels.append((ylabel, series))
    svgs = [gnuplot(out, f"{medium}_detectors", panels, f"{medium} visibility (m)", True, xtics)]
    sensor_panels = []
    for metric, ylabel, logy in [
            ("person_valid_fraction", "valid fraction of person pixels", []),
            ("person_median_abs_error_mm", "median |depth error| on people (mm)", ["logy"]),
            ("valid_fraction", "valid fraction of all pixels in reach", [])]:
        series = []
        for ci, camera in enumerate(cameras):
            pts = sorted((x_of({"x": a["visibility_m"]}), number(a[metric])) for a in accuracy
                         if a["medium"] == medium and a["camera"] == camera)
            series.append((camera, pts, False, ci + 1))
        sensor_panels.append((ylabel, series, *logy))
    svgs.append(gnuplot(out, f"{medium}_sensors", sensor_panels, f"{medium} visibility (m)", True,
                        xtics))
    return svgs


def fmt(v, digits=3):
    if v in ("", None):
        return "—"
    return f"{float(v):.{digits}f}"


def markdown_table(header, body):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in body]
    return "\n".join(lines) + "\n"


def study_table(rows, study):
    """Levels down, detectors across: AP all / easy and the 0-5 m median error (m)."""
    mine = [r for r in rows if r["study"] == study]
    variants = sorted({(r["camera"], r["detector"]) for r in mine})
    levels = list(dict.fromkeys(r["level"] for r in mine))
    header = ["level", "people (all / easy)"] + [f"{c} {d}" for c, d in variants]
    body = []
    for level in levels:
        at = {(r["camera"], r["detector"], r["category"]): r for r in mine if r["level"] == level}
        first = next(r for r in mine if r["level"] == level)
        easy = next(r for r in mine if r["level"] == level and r["category"] == "easy")
        row = [level, f"{first['people']} / {easy['people']}"]
        for c, d in variants:
            a, e = at[(c, d, "all")], at[(c, d, "easy")]
            row.append(f"{fmt(a['average_precision'])} / {fmt(e['average_precision'])} / "
                       f"{fmt(a['median_error_0_5_m'], 2)}")
        body.append(row)
    return markdown_table(header, body)


def write_summary(out, args, models, rows, accuracy, svgs, notes):
    md = ["# Misregistration and media: detector study", "",
          "Written by `scripts/detector_study.py " + " ".join(sys.argv[1:]) + "`.", "",
          f"Spec `{args.spec}`, {args.frames} frames per level (the same scenes at every level), "
          f"models `{models}`. Cells: AP of all people / AP of easy people / median "
          "localisation error (m) of the true positives 0-5 m from the rig.", ""]
    md += notes + [""]
    for study in ["translation", "rotation", "time"] + list(args.media):
        if any(r["study"] == study for r in rows):
            md += [f"## {study}", "", study_table(rows, study)]
    if accuracy:
        md += ["## Depth cameras in media", "",
               "Pixels whose true surface is within the camera's reach; error = measured − true "
               "z depth on the people's valid pixels.", ""]
        body = [[a["medium"], a["visibility_m"] or "clear", a["camera"], fmt(a["valid_fraction"]),
                 fmt(a["person_valid_fraction"]), fmt(a["person_median_error_mm"], 1),
                 fmt(a["person_median_abs_error_mm"], 1), fmt(a["median_abs_error_mm"], 1)]
                for a in accuracy]
        md.append(markdown_table(["medium", "visibility (m)", "camera", "valid (all)",
                                  "valid (people)", "median error people (mm)",
                                  "median |error| people (mm)", "median |error| all (mm)"], body))
    md += [f"![{s}]({s})" for s in svgs if s]
    write_atomic(os.path.join(out, "summary.md"), "\n".join(md) + "\n")


# ---- main --------------------------------------------------------------------------------------

def parse_args(argv):
    p = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        epilog="Outputs: OUT/results.csv, OUT/sensor_accuracy.csv, OUT/*.svg, OUT/summary.md; "
               "OUT/specs, OUT/data, OUT/calibrations, OUT/eval hold the levels' inputs.")
    p.add_argument("--out", required=True, help="study folder (created; reused when run again)")
    p.add_argument("--spec", default=os.path.join(ROOT, "assets", "datasets",
                                                  "mine_people_categories.yaml"),
                   help="dataset spec of the scenes (default mine_people_categories.yaml)")
    p.add_argument("--frames", type=int, default=50, help="frames per level (default 50)")
    p.add_argument("--tofir", default=os.path.join(ROOT, "build", "app", "tofir"))
    p.add_argument("--models", default=os.path.join(ROOT, "assets", "models"),
                   help="models folder (range_*.yml.gz, mlp.yml.gz, structured_light/)")
    p.add_argument("--studies", default="calibration,time,media",
                   help="any of calibration,time,media (default all three)")
    p.add_argument("--cameras", default=None,
                   help="depth cameras for the media study (default: every one of the rig)")
    p.add_argument("--calibration-camera", default="tof",
                   help="depth camera of the calibration and time studies (default tof: the "
                        "rig's first sensor, whose calibration calibration_error leaves alone)")
    p.add_argument("--translation-cm", default="0,1,2,3,5")
    p.add_argument("--translation-axis", default="y", choices=["x", "y", "z"],
                   help="rig axis of calibration_error.translation_m (default y: lateral)")
    p.add_argument("--rotation-deg", default="0,0.5,1,2,3")
    p.add_argument("--rotation-axis", default="pitch", choices=["roll", "pitch", "yaw"],
                   help="component of calibration_error.rotation_deg (default pitch: it turns "
                        "the camera about its own y axis, a pan; summary.md states the "
                        "rig-frame axis measured from the calibration)")
    p.add_argument("--time-ms", default="0,10,25,50")
    p.add_argument("--media", default="mist,dust")
    p.add_argument("--visibility-m", default="60,30,15,8,4")
    p.add_argument("--train-kinect", default=None, metavar="SPEC",
                   help="when MODELS lacks structured_light/: render SPEC (e.g. "
                        "assets/datasets/mine_people.yaml) and train the Kinect's models on it")
    p.add_argument("--train-frames", type=int, default=240)
    args = p.parse_args(argv)
    args.translation_cm = parse_list(args.translation_cm, "--translation-cm")
    args.rotation_deg = parse_list(args.rotation_deg, "--rotation-deg")
    args.time_ms = parse_list(args.time_ms, "--time-ms")
    args.visibility_m = parse_list(args.visibility_m, "--visibility-m")
    if any(v <= 0 for v in args.visibility_m):
        raise StudyError("--visibility-m: visibilities must be > 0")
    args.media = [m for m in args.media.split(",") if m]
    bad = [m for m in args.media if m not in ("mist", "dust")]
    if bad:
        raise StudyError(f"--media: unknown medium '{bad[0]}'; allowed: mist, dust")
    args.studies = [s for s in args.studies.split(",") if s]
    bad = [s for s in args.studies if s not in ("calibration", "time", "media")]
    if bad:
        raise StudyError(f"--studies: unknown study '{bad[0]}'; allowed: calibration, time, media")
    if args.frames < 1:
        raise StudyError("--frames must be at least 1")
    return args


def run(args):
    out = os.path.abspath(args.out)
    os.environ.setdefault("TOFIR_ASSETS", os.path.join(ROOT, "assets"))
    tofir = Tofir(args.tofir, os.path.join(out, "logs"))
    spec = load_spec(args.spec)
    cameras = depth_cameras(spec)
    if args.cameras:
        wanted = [c for c in args.cameras.split(",") if c]
        unknown = [c for c in wanted if c not in cameras]
        if unknown:
            raise StudyError(f"--cameras: '{unknown[0]}' is not a depth camera of the rig; it "
                             f"has: {', '.join(cameras)}")
        cameras = {c: cameras[c] for c in wanted}
    if args.calibration_camera not in depth_cameras(spec):
        raise StudyError(f"--calibration-camera: '{args.calibration_camera}' is not a depth "
                         "camera of the rig")
    used = set(cameras) | {args.calibration_camera}
    sensors = [s["name"] for s in spec["base"]["rig"]["sensors"]
               if s["name"] in used or s["name"] == THERMAL]
    models = kinect_models(tofir, args, out, args.models,
                           cameras if "media" in args.studies else {})
    clear = dataset(tofir, write_spec(out, "clear", clear_air(spec), args.spec),
                    os.path.join(out, "data", "clear"), args.frames, sensors)
    rows, accuracy, notes = [], [], []
    if "calibration" in args.studies:
        rows += calibration_study(tofir, args, out, spec, models, clear)
        for study in ("translation", "rotation"):
            worst = os.path.join(out, "calibrations", f"{study}_" + (
                f"{max(args.translation_cm):g}cm" if study == "translation"
                else f"{max(args.rotation_deg):g}deg"), "calibration.yaml")
            offset, angle, axis = thermal_misregistration(worst)
            notes.append(f"- {study}: at the largest level the believed thermal camera is "
                         f"{offset * 100:.2f} cm and {angle:.3f}° (rig-frame axis {axis}) off "
                         "the true one.")
    if "time" in args.studies:
        rows += time_study(tofir, args, out, spec, models, clear)
    if "media" in args.studies:
        r, accuracy = media_study(tofir, args, out, spec, models, clear, cameras, sensors)
        rows += r
    write_csv(os.path.join(out, "results.csv"), RESULT_COLUMNS, rows)
    write_csv(os.path.join(out, "sensor_accuracy.csv"), ACCURACY_COLUMNS, accuracy)
    svgs = []
    for study, xlabel in [("translation", f"translation error along rig {args.translation_axis} "
                                          "(cm)"),
                          ("rotation", f"rotation error: calibration_error.rotation_deg "
                                       f"{args.rotation_axis} (deg)"),
                          ("time", "thermal exposure after the ToF's, believed simultaneous "
                                   "(ms)")]:
        svgs += plot_errors(out, rows, study, xlabel, args.calibration_camera)
    for medium in (args.media if "media" in args.studies else []):
        svgs += plot_media(out, rows, accuracy, medium, list(cameras), args.visibility_m)
    write_summary(out, args, models, rows, accuracy, svgs, notes)
    progress(f"done: {os.path.join(out, 'summary.md')}")


def main(argv=None):
    try:
        run(parse_args(sys.argv[1:] if argv is None else argv))
    except StudyError as e:
        print(f"detector_study: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
