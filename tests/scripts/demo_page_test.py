#!/usr/bin/python3
"""The demo page (scripts/demo_page.py, docs/closed_loop.md "The demo") on two real 1 s runs of a
small analytic scene, open loop and closed loop (fusion), with ToF, thermal camera and Kinect:

- the colour-mapped depth strips: OpenCV's COLORMAP_TURBO of the depth images over the strip's
  scale, black exactly where nothing returned (no valid depth drawn black), the image's size; the
  scale the 95th percentile of the valid depths of the sampled frames rounded up to 0.5 m, as
  its caption says (docs/closed_loop.md "The demo"), and on frames of known depths the closed
  form of that rule;
- the page names no network address and inlines no image;
- the player's data: a strip per sensor, the time line's times, every image a relative path that
  exists, the ground-truth boxes those of labels.json and the detected boxes those of
  detections.json, per sensor;
- the page's script run by Node.js on a stand-in document: a frame shows its images and boxes,
  play steps to the last frame.

  demo_page_test.py --tofir build/app/tofir --out DIR
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys

import cv2
import numpy as np

SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts")
sys.path.insert(0, SCRIPTS)
import demo_player  # noqa: E402
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from script_checks import check, fail  # noqa: E402

# A person standing 8 m ahead of the rig (the ToF reads them wrapped, beyond the Kinect's 4 m)
# and a crate 3 m ahead to the left (within both depth sensors' range); the vehicle creeps.
SCENARIO = """\
name: demo_page_test
seed: 2
duration_s: 1
world:
  type: primitives
  air_temperature_c: 25
  objects:
    - {name: floor, shape: plane, size_m: [60, 20, 0], pose_m: [20, 0, 0], temperature_c: 25}
    - {name: crate, shape: box, size_m: [0.8, 0.8, 1.6], pose_m: [7.1, 0.9, 0.8], temperature_c: 25}
people:
  - {name: standing, start_m: [12.1, 0, 0], pose: standing, heading_deg: 180}
vehicle: {type: lhd, start_m: [0, 0, 0], speed_mps: 0.5}
rig:
  mount: vehicle
  pose_m: [4.1, 0, 2.0]
  sensors:
    - {name: tof, model: sr4000, pose_m: [0, 0.07, 0]}
    - {name: thermal, model: flir_a300}
    - {name: kinect, model: kinect_v1, pose_m: [0, -0.07, 0]}
detector:
  latency_s: 0.1
"""

ARGS = None


def run(cmd):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    check(r.returncode == 0, f"{' '.join(map(str, cmd))} exited {r.returncode}: {r.stderr[-2000:]}")
    return r.stdout


def load(path):
    with open(path) as f:
        return json.load(f)


def make_demo():
    demo = os.path.join(ARGS.out, "demo")
    shutil.rmtree(demo, ignore_errors=True)
    os.makedirs(demo)
    scenario = os.path.join(ARGS.out, "demo_page_test.yaml")
    with open(scenario, "w") as f:
        f.write(SCENARIO)
    common = ["run", scenario, "--duration", 1, "--rate", 5, "--threads", 2]
    run([ARGS.tofir] + common + ["--out", os.path.join(demo, "open_loop")])
    run([ARGS.tofir] + common + ["--out", os.path.join(demo, "closed_loop"), "--detector",
                                 "fusion"])
    run([sys.executable, os.path.join(SCRIPTS, "demo_page.py"), demo])
    return demo


def page_players(demo):
    with open(os.path.join(demo, "index.html")) as f:
        page = f.read()
    check(not re.search(r"https?://(?!www\.w3\.org/2000/svg)", page),
          "the page reaches the network")
    check("data:" not in page, "the page inlines an image")
    scripts = re.findall(r"<script>(.*?)</script>", page, re.S)
    check(len(scripts) == 1, f"{len(scripts)} scripts in the page, not 1")
    data = re.search(r"const TOFIR_PLAYERS = (.*?);\n", scripts[0]).group(1)
    return page, scripts[0], json.loads(data.replace("<\\/", "</"))


def expected_boxes(run_dir, frame, sensor, latest_detections):
    labels = load(os.path.join(run_dir, "frames", f"{frame:06d}", "labels.json"))
    gt = [p["sensors"][sensor]["box_xywh_px"] for p in labels["people"]
          if p["sensors"].get(sensor, {}).get("box_xywh_px")]
    det = [b["box"] for d in latest_detections or [] for b in d["boxes"] if b["sensor"] == sensor]
    return gt, det


def check_depth_strip(demo, view, k, source):
    """The strip image of frame k against its depth image; returns its number of valid pixels."""
    strip = cv2.imread(os.path.join(demo, view["src"][k]), cv2.IMREAD_UNCHANGED)
    depth = cv2.imread(source, cv2.IMREAD_UNCHANGED).astype(np.int64)
    check(strip.shape == depth.shape + (3,) and strip.dtype == np.uint8 and
          (view["width"], view["height"]) == (depth.shape[1], depth.shape[0]),
          f"{view['src'][k]}: {strip.shape} {strip.dtype} for a {depth.shape} depth image")
    valid = depth > 0
    black = np.all(strip == 0, axis=2)
    check(np.array_equal(black, ~valid),
          f"{view['src'][k]}: {int((black & valid).sum())} valid pixels black, "
          f"{int((~black & ~valid).sum())} pixels without return not black")
    scale = view["scale_mm"]
    level = np.minimum(255, (depth * 255 + scale // 2) // scale).astype(np.uint8)
    turbo = cv2.applyColorMap(level, cv2.COLORMAP_TURBO)
    check(np.array_equal(strip[valid], turbo[valid]), f"{view['src'][k]}: not OpenCV's TURBO")
    return int(valid.sum())


def check_depth_scale(view, sources):
    """The documented rule: the 95th percentile (NumPy's, of the measured depths) of the valid
    depths of about ten evenly spaced exposures, rounded up to 0.5 m, at least 0.5 m."""
    sampled = sources[::max(1, len(sources) // 10)]
    depths = np.concatenate([cv2.imread(p, cv2.IMREAD_UNCHANGED).ravel() for p in sampled])
    p95 = np.quantile(depths[depths > 0], 0.95, method="higher")
    want = max(500, int(np.ceil(p95 / 500)) * 500)
    check(view["scale_mm"] == want, f"{view['name']}: scale {view['scale_mm']} mm, the 95th "
          f"percentile {p95} mm of {len(sampled)} exposures gives {want} mm")
    check(f"red at {want / 1000:g} m," in view["caption"], f"caption {view['caption']!r}")


def check_scale_rule():
    """depth_scale_mm on frames of known depths: 1..2108 mm once each beside as many pixels
    without return. Sorted, the 95th percentile of the valid depths is the value at index
    ceil(0.95 * 2107) = 2002, 2003 mm, so 2.5 m (counting the zeros it would be 1898 mm, 2 m;
    rounding up to 1 m, 3 m); frames with no return give 1 m."""
    folder = os.path.join(ARGS.out, "scale_rule")
    os.makedirs(folder, exist_ok=True)
    depth = np.concatenate([np.arange(1, 2109), np.zeros(2108)]).astype(np.uint16)
    paths = [os.path.join(folder, f"{j:02d}.png") for j in range(12)]
    for j, path in enumerate(paths):
        rng = np.random.default_rng(j)
        cv2.imwrite(path, rng.permutation(depth).reshape(62, 68))
    check(demo_player.depth_scale_mm(paths) == 2500,
          f"scale {demo_player.depth_scale_mm(paths)} mm for a 95th percentile of 2003 mm")
    cv2.imwrite(paths[0], np.zeros((62, 68), np.uint16))
    check(demo_player.depth_scale_mm(paths[:1]) == 1000, "no return: not a 1 m scale")


def check_player_data(demo, players):
    check(sorted(players) == ["closed_loop", "open_loop"], f"players {sorted(players)}")
    det_boxes = 0
    for sub, p in players.items():
        run_dir = os.path.join(demo, sub)
        timeline = load(os.path.join(run_dir, "timeline.json"))
        check(p["times"] == [f["time_s"] for f in timeline],
              f"{sub}: times are not the time line's")
        names = [v["name"] for v in p["views"]]
        check(names == ["tof", "thermal", "kinect"], f"{sub}: strips {names}")
        for path in p["chase"] + [s for v in p["views"] for s in v["src"]]:
            check(path and not os.path.isabs(path) and os.path.isfile(os.path.join(demo, path)),
                  f"{sub}: image {path!r} is not a relative path to a file")
        check(p["chase"][-1].endswith(f"{round(p['times'][-1] * 10):06d}.png"),
              f"{sub}: chase frame {p['chase'][-1]} at {p['times'][-1]} s (10 fps)")
        latest = None
        for k in range(len(p["times"])):
            det_path = os.path.join(run_dir, "frames", f"{k:06d}", "detections.json")
            if os.path.exists(det_path) and load(det_path)["ran"]:
                latest = load(det_path)["detections"]
            for v in p["views"]:
                gt, det = expected_boxes(run_dir, k, v["name"], latest)
                check([b[:4] for b in v["gt"][k]] == gt, f"{sub} frame {k} {v['name']}: gt boxes")
                check([b[:4] for b in v["det"][k]] == det, f"{sub} frame {k} {v['name']}: det")
                det_boxes += len(det)
        for v in p["views"]:
            if v["name"] == "thermal":
                check(v["src"][0] == f"{sub}/frames/000000/thermal_preview.png", v["src"][0])
                continue
            # Every sensor exposes in every frame of this scenario: strip k is frame k's.
            check(v["src"] == [f"player/{sub}/{v['name']}/{k:06d}.png" for k in
                               range(len(p["times"]))], f"{sub} {v['name']}: strips {v['src']}")
            sources = [os.path.join(run_dir, "frames", f"{k:06d}", f"{v['name']}_depth_mm.png")
                       for k in range(len(p["times"]))]
            valid = sum(check_depth_strip(demo, v, k, source) for k, source in enumerate(sources))
            check(valid > 0, f"{sub} {v['name']}: no depth returned in any frame")
            check_depth_scale(v, sources)
        check(any(v["gt"][k] for v in p["views"] for k in range(len(p["times"]))),
              f"{sub}: no ground-truth box in any strip")
    check(det_boxes > 0, "the closed loop's detections drew no box")


# A stand-in for the browser's document: elements by id with the properties the script sets.
NODE_HARNESS = """
const elements = {};
const document = {getElementById: id => (elements[id] = elements[id] || {id, style: {}})};
let pending = [];
const setTimeout = (f, ms) => { pending.push([f, ms]); return pending.length; };
const clearTimeout = () => {};
%s
const shown = {};
for (const run of Object.keys(TOFIR_PLAYERS)) {
  const n = TOFIR_PLAYERS[run].times.length;
  tofirShow(run, n - 1);
  const last = {};
  TOFIR_PLAYERS[run].views.forEach((v, j) => {
    last[v.name] = {src: elements[run + '-img-' + j].src,
                    rects: (elements[run + '-boxes-' + j].innerHTML.match(/<rect /g) || []).length};
  });
  tofirShow(run, 0);
  tofirToggle(run);
  const delays = [];
  while (pending.length) { const [f, ms] = pending.shift(); delays.push(ms); f(); }
  shown[run] = {last, chase: elements[run + '-chase'].src,
                time: elements[run + '-time'].textContent,
                slider: elements[run + '-slider'].value,
                button: elements[run + '-play'].textContent, delays};
}
console.log(JSON.stringify(shown));
"""


def check_script(script, players):
    node = shutil.which("node") or shutil.which("nodejs")
    check(node, "Node.js is missing (scripts/install-deps.sh installs it)")
    path = os.path.join(ARGS.out, "player_harness.js")
    with open(path, "w") as f:
        f.write(NODE_HARNESS % script)
    shown = json.loads(run([node, path]))
    for sub, p in players.items():
        s, n = shown[sub], len(p["times"])
        for v in p["views"]:
            want = 2 * (len(v["gt"][n - 1]) + len(v["det"][n - 1]))  # each box and its halo
            check(s["last"][v["name"]] == {"src": v["src"][n - 1], "rects": want},
                  f"{sub} {v['name']}: the script shows {s['last'][v['name']]}")
        check(s["slider"] == n - 1 and s["button"] == "play" and s["chase"] == p["chase"][-1],
              f"{sub}: play ended at {s}")
        check(s["time"] == f"t = {p['times'][-1]:.2f} s (frame {n} of {n})", s["time"])
        steps = [round(1000 * (b - a)) for a, b in zip(p["times"], p["times"][1:])]
        check([round(d) for d in s["delays"]] == steps, f"{sub}: play delays {s['delays']}")


def main():
    global ARGS
    parser = argparse.ArgumentParser()
    parser.add_argument("--tofir", required=True)
    parser.add_argument("--out", required=True)
    ARGS = parser.parse_args()
    ARGS.out = os.path.abspath(ARGS.out)
    os.makedirs(ARGS.out, exist_ok=True)
    check_scale_rule()
    demo = make_demo()
    script, players = page_players(demo)[1:]
    check_player_data(demo, players)
    check_script(script, players)
    print("demo_page: ok")


if __name__ == "__main__":
    main()
