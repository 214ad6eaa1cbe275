"""The demo page's frame player (docs/closed_loop.md "The demo"): per run, the chase view beside
one strip per rig sensor, each with the ground-truth boxes of labels.json and the detector's boxes
of detections.json drawn over it, a slider and a play button stepping through the time-line
frames. Only the standard library; the page works from file:// without a network.

Strips: a sensor's `<name>_preview.png` when the run writes one (the thermal camera), else its
measured `<name>_depth_mm.png` colour-mapped (turbo, near blue, no return black) over a range
fixed for the whole run, written to DEMO/player/<run>/<sensor>/NNNNNN.png; the page references
every image by its relative path.
"""
import html
import json
import os
import shutil

import stdlib_png

STRIP_HEIGHT_PX = 176
SCALE_SAMPLE_FRAMES = 10  # frames sampled per sensor for its colour scale
SCALE_PERCENTILE = 0.95   # as eval/report/previews.h: long drifts keep their contrast


def load(path):
    with open(path) as f:
        return json.load(f)


def write_atomic(path, data):
    """Writes bytes (or text) under a temporary name and renames it into place."""
    tmp = path + ".tmp"
    with open(tmp, "wb" if isinstance(data, bytes) else "w") as f:
        f.write(data)
    os.replace(tmp, path)


# Google's Turbo colour map (A. Mikhailov, "Turbo, An Improved Rainbow Colormap for
# Visualization", Google AI blog 2019; Apache 2.0) as 256 8-bit RGB entries, low to high: OpenCV's
# COLORMAP_TURBO table, which eval/report/previews.h's depth previews use.
TURBO_RGB = bytes.fromhex(
    "30123b32154333184a341b51351e5836215f37246638276d392a733a2d793b2f803c32863d358b3e3891"
    "3f3b973f3e9c4040a24143a74146ac4249b1424bb5434eba4451bf4454c34456c74559cb455ccf455ed3"
    "4661d64664da4666dd4669e0466be3476ee64771e94773eb4776ee4778f0477bf2467df44680f64682f8"
    "4685fa4687fb458afc458cfd448ffe4391fe4294ff4196ff4099ff3e9bfe3d9efe3ba0fd3aa3fc38a5fb"
    "37a8fa35abf833adf731aff52fb2f42eb4f22cb7f02ab9ee28bceb27bee925c0e723c3e422c5e220c7df"
    "1fc9dd1ecbda1ccdd81bd0d51ad2d21ad4d019d5cd18d7ca18d9c818dbc518ddc218dec018e0bd19e2bb"
    "19e3b91ae4b61ce6b41de7b21fe9af20eaac22ebaa25eca727eea42aefa12cf09e2ff19b32f29835f394"
    "38f4913cf58e3ff68a43f78746f8844af8804ef97d52fa7a55fa7659fb735dfc6f61fc6c65fd6969fd66"
    "6dfe6271fe5f75fe5c79fe597dff5680ff5384ff5188ff4e8bff4b8fff4992ff4796fe4499fe429cfe40"
    "9ffd3fa1fd3da4fc3ca7fc3aa9fb39acfb38affa37b1f936b4f836b7f735b9f635bcf534bef434c1f334"
    "c3f134c6f034c8ef34cbed34cdec34d0ea34d2e935d4e735d7e535d9e436dbe236dde037dfdf37e1dd37"
    "e3db38e5d938e7d739e9d539ebd339ecd13aeecf3aefcd3af1cb3af2c93af4c73af5c53af6c33af7c13a"
    "f8be39f9bc39faba39fbb838fbb637fcb336fcb136fdae35fdac34fea933fea732fea431fea130fe9e2f"
    "fe9b2dfe992cfe962bfe932afe9029fd8d27fd8a26fc8725fc8423fb8122fb7e21fa7b1ff9781ef9751d"
    "f8721cf76f1af66c19f56918f46617f36315f26014f15d13f05b12ef5811ed5510ec530feb500eea4e0d"
    "e84b0ce7490ce5470be4450ae2430ae14109df3f08dd3d08dc3b07da3907d83706d63506d43305d23105"
    "d02f05ce2d04cc2b04ca2a04c82803c52603c32503c12302be2102bc2002b91e02b71d02b41b01b21a01"
    "af1801ac1701a91601a71401a41301a112019e10019b0f01980e01950d01920b018e0a018b0902880802"
    "8507028106027e05027a0403")


def depth_index(depth_mm, scale_mm):
    """The colour-map level 0..255 of a depth in mm over [0, scale_mm] (0 mm, no return, is drawn
    black instead)."""
    return min(255, (depth_mm * 255 + scale_mm // 2) // scale_mm)


def depth_lut(scale_mm):
    """Per depth in mm (0..65535) its 3 RGB bytes: turbo over [0, scale_mm], 0 mm black."""
    palette = [TURBO_RGB[3 * level:3 * level + 3] for level in range(256)]
    lut = [palette[depth_index(v, scale_mm)] for v in range(65536)]
    lut[0] = b"\x00\x00\x00"
    return lut


def depth_scale_mm(paths):
    """The run's fixed colour range for one depth sensor: the 95th percentile of the valid depths
    of a few evenly spaced frames, rounded up to 0.5 m (1 m when nothing returned)."""
    step = max(1, len(paths) // SCALE_SAMPLE_FRAMES)
    samples = []
    for path in paths[::step]:
        _, _, _, depth = stdlib_png.read_png(path)
        samples.extend(v for v in depth[::7] if v > 0)
    if not samples:
        return 1000
    samples.sort()
    p = samples[min(len(samples) - 1, int(SCALE_PERCENTILE * len(samples)))]
    return max(500, -(-p // 500) * 500)


def colour_map_depth(src, dst, lut):
    width, height, channels, depth = stdlib_png.read_png(src)
    if channels != 1:
        raise ValueError(f"{src}: a depth image has one channel, not {channels}")
    rgb = b"".join(map(lut.__getitem__, depth))
    write_atomic(dst, stdlib_png.encode_rgb_png(width, height, rgb))
    return width, height


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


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
    width, height = png_size(images[exposures[0]])
    return images, {"width": width, "height": height, "caption": f"{name}: {name}_preview.png"}


def depth_strip(name, exposures, out_dir):
    """The sensor's measured depth of each exposure colour-mapped into out_dir (frame folder ->
    image)."""
    sources = {d: os.path.join(d, f"{name}_depth_mm.png") for d in exposures}
    scale = depth_scale_mm(list(sources.values()))
    lut = depth_lut(scale)
    os.makedirs(out_dir, exist_ok=True)
    images = {}
    for d, source in sources.items():
        images[d] = os.path.join(out_dir, os.path.basename(d) + ".png")
        width, height = colour_map_depth(source, images[d], lut)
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
