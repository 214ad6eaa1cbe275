"""The demo page's frame player (docs/closed_loop.md "The demo"): per run, the chase view beside
one strip per rig sensor, each with the ground-truth boxes of labels.json and the detector's boxes
of detections.json drawn over it, a slider and a play button stepping through the time-line
frames. The images are read, colour-mapped and written with OpenCV (python3-opencv, which
scripts/install-deps.sh installs); the page works from file:// without a network.

Strips: a sensor's `<name>_preview.png` when the run writes one (the thermal camera), else its
measured `<name>_depth_mm.png` colour-mapped (OpenCV's TURBO, near blue, no return black) over a
range fixed for the whole run, written to DEMO/player/<run>/<sensor>/NNNNNN.png; the page
references every image by its relative path.
"""
import html
import json
import os
import shutil

import cv2
import numpy as np

STRIP_HEIGHT_PX = 176
SCALE_SAMPLE_FRAMES = 10  # frames sampled per sensor for its colour scale
SCALE_PERCENTILE = 0.95   # as eval/report/previews.h: long drifts keep their contrast


def load(path):
    with open(path) as f:
        return json.load(f)


def write_atomic(path, text):
    """Writes text under a temporary name and renames it into place."""
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def read_depth_mm(path):
    """A depth image in mm (uint16, 0 = no return) as OpenCV reads it, unchanged."""
    depth = cv2.imread(path, cv2.IMREAD_UNCHANGED)
    if depth is None or depth.ndim != 2 or depth.dtype != np.uint16:
        raise ValueError(f"{path}: not a one-channel 16-bit depth PNG")
    return depth


def depth_scale_mm(paths):
    """The run's fixed colour range for one depth sensor: the 95th percentile of the valid depths
    of a few evenly spaced frames, rounded up to 0.5 m (1 m when nothing returned)."""
    step = max(1, len(paths) // SCALE_SAMPLE_FRAMES)
    depths = np.concatenate([read_depth_mm(p).ravel() for p in paths[::step]])
    valid = depths[depths > 0]
    if valid.size == 0:
        return 1000
    p = int(np.quantile(valid, SCALE_PERCENTILE, method="higher"))  # a measured depth
    return max(500, -(-p // 500) * 500)


def colour_map_depth(src, dst, scale_mm):
    """Writes src's depth as OpenCV's TURBO over [0, scale_mm] (near blue), black where nothing
    returned; returns the image's (width, height)."""
    depth = read_depth_mm(src).astype(np.int64)
    level = np.minimum(255, (depth * 255 + scale_mm // 2) // scale_mm).astype(np.uint8)
    bgr = cv2.applyColorMap(level, cv2.COLORMAP_TURBO)
    bgr[depth == 0] = 0
    write_image_atomic(dst, bgr)
    return depth.shape[1], depth.shape[0]


def write_image_atomic(path, image):
    """cv2.imwrite under a temporary name (same extension, so the same format) and a rename."""
    root, ext = os.path.splitext(path)
    tmp = root + ".tmp" + ext
    if not cv2.imwrite(tmp, image):
        raise OSError(f"{tmp}: OpenCV could not write the image")
    os.replace(tmp, path)


def image_size(path):
    """(width, height) of an image as OpenCV reads it."""
    image = cv2.imread(path, cv2.IMREAD_UNCHANGED)
    if image is None:
        raise ValueError(f"{path}: OpenCV cannot read the image")
    return image.shape[1], image.shape[0]


def latest(items, k):
    """items[j] for the largest j <= k with items[j] not None, else None."""
    for j in range(k, -1, -1):
        if items[j] is not None:
            return items[j]
    return None


def run_frames(run_dir):
    """Per time-line frame: its folder, time, the sensors exposing in it, its labels and (closed
    loop, when the pipeline ran) its detections."""
    frames = []
    for entry in load(os.path.join(run_dir, "timeline.json")):
        folder = os.path.join(run_dir, "frames", f"{entry['frame']:06d}")
        labels_path = os.path.join(folder, "labels.json")
        if not os.path.exists(labels_path):
            continue
        det_path = os.path.join(folder, "detections.json")
        det = load(det_path) if os.path.exists(det_path) else None
        frames.append({"dir": folder, "t": entry["time_s"],
                       "sensors": [e["sensor"] for e in entry["exposures"]],
                       "labels": load(labels_path),
                       "detections": det["detections"] if det and det.get("ran") else None})
    return frames


def ground_truth_boxes(labels, sensor):
    boxes = [(p["sensors"].get(sensor) or {}).get("box_xywh_px") for p in labels["people"]]
    return [b + [html.escape(p["name"])] for b, p in zip(boxes, labels["people"]) if b]


def detected_boxes(detections, sensor):
    return [b["box"] + [f"score {d['score']:.2f}"]
            for d in detections or [] for b in d["boxes"] if b["sensor"] == sensor]


def preview_strip(name, exposures):
    """The sensor's own 8-bit preview of each exposure (frame folder -> image)."""
    images = {d: os.path.join(d, f"{name}_preview.png") for d in exposures}
    width, height = image_size(images[exposures[0]])
    return images, {"width": width, "height": height, "caption": f"{name}: {name}_preview.png"}


def depth_strip(name, exposures, out_dir):
    """The sensor's measured depth of each exposure colour-mapped into out_dir (frame folder ->
    image)."""
    sources = {d: os.path.join(d, f"{name}_depth_mm.png") for d in exposures}
    scale = depth_scale_mm(list(sources.values()))
    os.makedirs(out_dir, exist_ok=True)
    images = {}
    for d, source in sources.items():
        images[d] = os.path.join(out_dir, os.path.basename(d) + ".png")
        width, height = colour_map_depth(source, images[d], scale)
    return images, {"width": width, "height": height, "scale_mm": scale,
                    "caption": f"{name}: {name}_depth_mm.png, blue near to red at "
                               f"{scale / 1000:g} m, black no return"}


def sensor_view(name, frames, demo_dir, sub):
    """One strip: per frame the image of the sensor's latest exposure (None before its first), its
    ground-truth boxes and the latest detections' boxes in this sensor's pixels; None for a
    sensor without an image to show."""
    exposed = [f["dir"] if name in f["sensors"] else None for f in frames]
    exposures = [d for d in exposed if d]
    if not exposures:
        return None
    if os.path.exists(os.path.join(exposures[0], f"{name}_preview.png")):
        images, view = preview_strip(name, exposures)
    elif os.path.exists(os.path.join(exposures[0], f"{name}_depth_mm.png")):
        images, view = depth_strip(name, exposures, os.path.join(demo_dir, "player", sub, name))
    else:
        return None
    labels_of = {f["dir"]: f["labels"] for f in frames}
    detections = [f["detections"] for f in frames]
    view.update(name=name, src=[], gt=[], det=[])
    for k in range(len(frames)):
        source = latest(exposed, k)
        view["src"].append(os.path.relpath(images[source], demo_dir) if source else None)
        view["gt"].append(ground_truth_boxes(labels_of[source], name) if source else [])
        view["det"].append(detected_boxes(latest(detections, k), name))
    return view


def chase_frames(run_dir, frames, duration_s, demo_dir):
    """Per frame the chase preview nearest its time (preview k is at k / fps; fps from the
    number of previews over the run's duration), None without previews."""
    chase_dir = os.path.join(run_dir, "previews", "chase")
    names = sorted(os.listdir(chase_dir)) if os.path.isdir(chase_dir) else []
    if not names:
        return [None] * len(frames)
    fps = len(names) / duration_s
    nearest = [names[min(len(names) - 1, round(f["t"] * fps))] for f in frames]
    return [os.path.relpath(os.path.join(chase_dir, n), demo_dir) for n in nearest]


def player_data(run_dir, sub, demo_dir, duration_s):
    """What the page's script steps through for one run (DEMO/player/<sub>/ rewritten)."""
    shutil.rmtree(os.path.join(demo_dir, "player", sub), ignore_errors=True)
    frames = run_frames(run_dir)
    names = list(dict.fromkeys(s for f in frames for s in f["sensors"]))
    views = [v for v in (sensor_view(n, frames, demo_dir, sub) for n in names) if v]
    return {"times": [f["t"] for f in frames],
            "chase": chase_frames(run_dir, frames, duration_s, demo_dir), "views": views}


def player_html(sub, data):
    """The player's markup, showing frame 0; the script (player_script) draws the boxes."""
    if not data["times"]:
        return "<p>no frames to play</p>"
    chase = data["chase"][0]
    parts = ['<div class="player"><div class="views">']
    if chase:
        parts.append(f'<figure><img id="{sub}-chase" src="{html.escape(chase)}" width="640" '
                     'alt="chase view"><figcaption>chase view (previews/chase)</figcaption>'
                     '</figure>')
    parts.append('<div class="strips">')
    for j, v in enumerate(data["views"]):
        w = round(STRIP_HEIGHT_PX * v["width"] / v["height"])
        src = html.escape(v["src"][0] or "")
        parts.append(f'<figure><div class="frame" style="width:{w}px;height:{STRIP_HEIGHT_PX}px">'
                     f'<img id="{sub}-img-{j}" src="{src}" width="{w}" '
                     f'height="{STRIP_HEIGHT_PX}" alt="{html.escape(v["name"])}">'
                     f'<svg id="{sub}-boxes-{j}" viewBox="0 0 {v["width"]} {v["height"]}" '
                     'preserveAspectRatio="none" xmlns="http://www.w3.org/2000/svg"></svg></div>'
                     f'<figcaption>{html.escape(v["caption"])}</figcaption></figure>')
    parts.append("</div></div>")
    n = len(data["times"])
    parts.append(f'<div class="controls"><button id="{sub}-play" '
                 f'onclick="tofirToggle(\'{sub}\')">play</button> '
                 f'<input id="{sub}-slider" type="range" min="0" max="{n - 1}" value="0" '
                 f'oninput="tofirShow(\'{sub}\', +this.value)"> <span id="{sub}-time">'
                 f't = {data["times"][0]:.2f} s</span></div></div>')
    return "".join(parts)


PLAYER_CSS = """
.views{display:flex;flex-wrap:wrap;gap:8px;align-items:flex-start}
.strips{display:flex;flex-wrap:wrap;gap:8px;max-width:520px}
figure{margin:0} figcaption{font-size:11px;color:#444;max-width:260px}
.frame{position:relative}
.frame img,.frame svg{position:absolute;left:0;top:0;width:100%;height:100%}
.gt,.det,.halo{fill:none;vector-effect:non-scaling-stroke}
.halo{stroke:#000;stroke-width:4;opacity:.6}
.gt{stroke:#fff;stroke-width:1.5;stroke-dasharray:4 3}
.det{stroke:#39ff14;stroke-width:2}
.controls{margin:6px 0 18px} .controls input{width:480px;vertical-align:middle}
"""

# Steps every view of a run to frame k: images, boxes (a dark halo under each so that they show
# on any image), slider and time; play steps at the frames' own spacing in time.
PLAYER_JS = """
const tofirTimers = {};
function tofirRects(boxes, cls) {
  return boxes.map(b => {
    const at = `x="${b[0]}" y="${b[1]}" width="${b[2]}" height="${b[3]}"`;
    return `<rect class="halo" ${at}/><rect class="${cls}" ${at}><title>${b[4]}</title></rect>`;
  }).join('');
}
function tofirImage(img, src) {
  if (!img) return;
  img.style.visibility = src ? 'visible' : 'hidden';
  if (src) img.src = src;
}
function tofirShow(run, k) {
  const p = TOFIR_PLAYERS[run];
  tofirImage(document.getElementById(run + '-chase'), p.chase[k]);
  p.views.forEach((v, j) => {
    tofirImage(document.getElementById(run + '-img-' + j), v.src[k]);
    document.getElementById(run + '-boxes-' + j).innerHTML =
        tofirRects(v.gt[k], 'gt') + tofirRects(v.det[k], 'det');
  });
  document.getElementById(run + '-slider').value = k;
  document.getElementById(run + '-time').textContent =
      't = ' + p.times[k].toFixed(2) + ' s (frame ' + (k + 1) + ' of ' + p.times.length + ')';
}
function tofirStop(run) {
  clearTimeout(tofirTimers[run]);
  delete tofirTimers[run];
  document.getElementById(run + '-play').textContent = 'play';
}
function tofirToggle(run) {
  if (run in tofirTimers) return tofirStop(run);
  const p = TOFIR_PLAYERS[run];
  let k = +document.getElementById(run + '-slider').value;
  if (k >= p.times.length - 1) k = 0;
  document.getElementById(run + '-play').textContent = 'pause';
  const step = () => {
    tofirShow(run, k);
    if (k + 1 >= p.times.length) return tofirStop(run);
    tofirTimers[run] = setTimeout(step, 1000 * (p.times[k + 1] - p.times[k]));
    k += 1;
  };
  step();
}
Object.keys(TOFIR_PLAYERS).forEach(run => tofirShow(run, 0));
"""


def player_script(players):
    """The page's one script: the players' data and the stepping code."""
    data = json.dumps(players, separators=(",", ":")).replace("</", "<\\/")
    return f"<script>\nconst TOFIR_PLAYERS = {data};\n{PLAYER_JS}</script>"
