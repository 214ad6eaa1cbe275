#!/usr/bin/python3
"""The page `make demo` opens with (docs/closed_loop.md "The demo"): one verdict line per run,
then per run a timeline of the vehicle's speed, each person's distance from the rig, when each
sensor saw them and the detector tracked them, the alerts, the brake onset and any collision,
a frame player (the chase view beside each sensor's image with the ground-truth and detected
boxes, scripts/demo_player.py), with links to the frames, events.json and the thermal report.

Reads DEMO/open_loop and DEMO/closed_loop (two `tofir run` folders of the same scenario) and
writes DEMO/index.html and the colour-mapped depth images of DEMO/player/. Needs NumPy and
OpenCV (python3-numpy, python3-opencv: scripts/install-deps.sh installs them for /usr/bin/python3).

  /usr/bin/python3 scripts/demo_page.py out/demo
"""
import argparse
import html
import os
import sys

from demo_player import load, player_data, player_html, player_script, write_atomic, PLAYER_CSS


def frames_of(run_dir):
    """Per frame: time, vehicle position along x, each person's range and sensors seeing them,
    and (closed loop) the alert level and whether a confirmed track existed."""
    frames_dir = os.path.join(run_dir, "frames")
    rows = []
    for name in sorted(os.listdir(frames_dir)):
        labels_path = os.path.join(frames_dir, name, "labels.json")
        if not os.path.exists(labels_path):
            continue
        labels = load(labels_path)
        row = {"t": labels["time_s"], "x": labels["rig_in_world"]["t_m"][0], "people": {}}
        for p in labels["people"]:
            seen = [s for s, v in p.get("sensors", {}).items() if v.get("visible_pixels", 0) >= 20]
            row["people"][p["name"]] = {"range": p["range_m"], "seen": seen}
        det_path = os.path.join(frames_dir, name, "detections.json")
        if os.path.exists(det_path):
            det = load(det_path)
            if det.get("ran"):
                row["level"] = det["assessment"]["level"]
                row["confirmed"] = sum(1 for t in det["tracks"] if t["confirmed"])
                row["detections"] = len(det["detections"])
        rows.append(row)
    # Speed by differences of the rig's position.
    for a, b in zip(rows, rows[1:]):
        a["speed"] = (b["x"] - a["x"]) / max(b["t"] - a["t"], 1e-9)
    if rows:
        rows[-1]["speed"] = rows[-2]["speed"] if len(rows) > 1 else 0.0
    return rows


def fmt(v, unit, digits=2):
    return "—" if v is None else f"{v:.{digits}f} {unit}"


def why_hit(rows, events):
    """For a closed loop that still collided: until when each sensor saw the person that was
    hit, against the sensors the loop used, and what the loop made of them."""
    loop = events.get("closed_loop")
    if not loop or not events["collisions"]:
        return ""
    c = events["collisions"][0]
    name, t_hit = c["person"], c["time_s"]
    last = {}
    for r in rows:
        if r["t"] <= t_hit and name in r["people"]:
            for s in r["people"][name]["seen"]:
                last[s] = r["t"]
    seen = ", ".join(f"{s} until {t:.2f} s" for s, t in sorted(last.items())) or "no sensor"
    person = next((p for p in loop["people"] if p["name"] == name), {})
    confirmed = person.get("first_confirmed_track")
    track = (f"a confirmed track from {confirmed['time_s']:.2f} s" if confirmed
             else "no confirmed track")
    alerts = [a for a in loop["alerts"] if a["level"] in ("warning", "intervention")]
    return (f"Why: {name} was seen by {seen} (collision at {t_hit:.2f} s); the loop uses "
            f"{loop['thermal_sensor'] or '-'} and {loop['depth_sensor'] or '-'}, made {track} "
            f"and raised {len(alerts)} warning or intervention alerts.")


def verdict(label, events):
    """One line: what happened to the vehicle and, closed loop, what the detector did."""
    v = events.get("vehicle", {})
    parts = []
    loop = events.get("closed_loop")
    if loop:
        for p in loop["people"]:
            c = p["first_confirmed_track"]
            if c:
                parts.append(f"{p['name']} confirmed at {c['range_m']:.1f} m at {c['time_s']:.2f} s")
        for a in loop["alerts"]:
            if a["level"] in ("warning", "intervention"):
                why = " — a FALSE alert (nobody truly in the path)" if a["false_alert"] else ""
                parts.append(f"{a['level']} at {a['time_s']:.2f} s{why}")
                break
    if events["collisions"]:
        c = events["collisions"][0]
        parts.append(f"collision with {c['person']} at {c['time_s']:.2f} s at "
                     f"{c['vehicle_speed_mps']:.1f} m/s")
    elif v.get("stop_s") is not None:
        parts.append(f"stopped at {v['stop_s']:.2f} s, {v['stop_margin_m']:.1f} m from the nearest "
                     "person")
    else:
        parts.append("no collision, did not stop")
    return f"<b>{html.escape(label)}</b>: " + ", ".join(html.escape(p) for p in parts)


def timeline_svg(rows, events, width=900, plot_h=200):
    """Speed and each person's range against time; shaded where the person is seen by each
    sensor; alert levels as a band; brake onset and collisions as vertical lines."""
    if not rows:
        return "<p>no frames</p>"
    t0, t1 = rows[0]["t"], max(rows[-1]["t"], 1e-6)
    names = list(rows[0]["people"].keys())
    r_max = max([p["range"] for r in rows for p in r["people"].values()] + [1.0])
    r_max = min(r_max, 40.0)
    left, right, top, band = 90, 20, 20, 14
    height = top + plot_h + 6 + band * (len(names) * 3 + 1) + 24
    def X(t):
        return left + (t - t0) / (t1 - t0) * (width - left - right)
    def Y(r):
        return top + plot_h * (1 - min(r, r_max) / r_max)
    colours = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b"]
    svg = [f'<svg width="{width}" height="{height}" xmlns="http://www.w3.org/2000/svg" '
           'font-family="sans-serif" font-size="11">',
           f'<rect x="{left}" y="{top}" width="{width-left-right}" height="{plot_h}" fill="none" '
           'stroke="#999"/>']
    for r in range(0, int(r_max) + 1, 5):
        svg.append(f'<text x="{left-5}" y="{Y(r)+4}" text-anchor="end">{r}</text>')
    svg.append(f'<text x="5" y="{top+10}">m, m/s</text>')
    for k, name in enumerate(names):
        pts = " ".join(f"{X(r['t']):.1f},{Y(r['people'][name]['range']):.1f}" for r in rows)
        svg.append(f'<polyline points="{pts}" fill="none" stroke="{colours[k % 5]}"/>')
        svg.append(f'<text x="{width-right-150}" y="{top+14+12*k}" fill="{colours[k % 5]}">'
                   f'range to {html.escape(name)}</text>')
    pts = " ".join(f"{X(r['t']):.1f},{Y(r.get('speed', 0)):.1f}" for r in rows)
    svg.append(f'<polyline points="{pts}" fill="none" stroke="black" stroke-dasharray="4 2"/>')
    svg.append(f'<text x="{width-right-150}" y="{top+14+12*len(names)}">speed (dashed)</text>')
    # Bands: per person and sensor, the frames that see them; then the alert level.
    y = top + plot_h + 6
    dt = (t1 - t0) / max(len(rows) - 1, 1)
    for k, name in enumerate(names):
        for sensor in ("tof", "thermal", "kinect"):
            svg.append(f'<text x="{left-5}" y="{y+10}" text-anchor="end">{name[:8]} {sensor}</text>')
            for r in rows:
                if sensor in r["people"][name]["seen"]:
                    svg.append(f'<rect x="{X(r["t"]):.1f}" y="{y}" width="{max(X(r["t"]+dt)-X(r["t"]), 1):.1f}" '
                               f'height="{band-3}" fill="{colours[k % 5]}" opacity="0.6"/>')
            y += band
    level_colour = {"awareness": "#ffe08a", "warning": "#ff9f40", "intervention": "#d62728"}
    svg.append(f'<text x="{left-5}" y="{y+10}" text-anchor="end">alert</text>')
    for r in rows:
        c = level_colour.get(r.get("level"))
        if c:
            svg.append(f'<rect x="{X(r["t"]):.1f}" y="{y}" width="{max(X(r["t"]+dt)-X(r["t"]), 1):.1f}" '
                       f'height="{band-3}" fill="{c}"/>')
    v = events.get("vehicle", {})
    if v.get("brake_start_s") is not None:
        xb = X(v["brake_start_s"])
        svg.append(f'<line x1="{xb}" y1="{top}" x2="{xb}" y2="{y+band}" stroke="#d62728"/>'
                   f'<text x="{xb+3}" y="{top+plot_h-4}" fill="#d62728">brake</text>')
    for c in events["collisions"]:
        xc = X(c["time_s"])
        svg.append(f'<line x1="{xc}" y1="{top}" x2="{xc}" y2="{y+band}" stroke="black" '
                   f'stroke-width="2"/><text x="{xc+3}" y="{top+12}">collision</text>')
    for s in range(int(t0), int(t1) + 1):
        svg.append(f'<text x="{X(s)}" y="{height-8}" text-anchor="middle">{s} s</text>')
    svg.append("</svg>")
    return "\n".join(svg)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("demo", help="folder holding open_loop/ and closed_loop/")
    args = parser.parse_args()
    runs = [("open loop", "open_loop"), ("closed loop (fusion, intervention)", "closed_loop")]
    body, verdicts, players = [], [], {}
    for label, sub in runs:
        run_dir = os.path.join(args.demo, sub)
        events_path = os.path.join(run_dir, "events.json")
        if not os.path.exists(events_path):
            sys.exit(f"demo_page: {events_path} missing (run make demo)")
        events = load(events_path)
        verdicts.append(verdict(label, events))
        links = [f'<a href="{sub}/events.json">events.json</a>', f'<a href="{sub}/frames/">frames</a>']
        if os.path.exists(os.path.join(run_dir, "previews", "chase.mp4")):
            links.append(f'<a href="{sub}/previews/chase.mp4">chase.mp4</a> (MPEG-4 part 2: '
                         'plays in VLC or mpv, not in browsers)')
        if os.path.exists(os.path.join(run_dir, "report.html")):
            links.append(f'<a href="{sub}/report.html">thermal detector report</a>')
        rows = frames_of(run_dir)
        why = why_hit(rows, events)
        if why:
            verdicts[-1] += "<br>&nbsp;&nbsp;" + html.escape(why)
        body.append(f"<h2>{html.escape(label)}</h2><p>{' · '.join(links)}</p>")
        body.append(timeline_svg(rows, events))
        players[sub] = player_data(run_dir, sub, args.demo, events["duration_s"])
        body.append(player_html(sub, players[sub]))
    page = ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>tofir demo</title>"
            f"<style>{PLAYER_CSS}</style></head>"
            "<body style='font-family:sans-serif;max-width:1200px'><h1>tofir demo: the default "
            "scenario open and closed loop</h1><p>" + "<br>".join(verdicts) + "</p>" +
            "".join(body) + "<p>Timeline: ranges from the labels (ground truth), sensor bands "
            "where at least 20 pixels of a person are visible, alert levels from the detector's "
            "detections.json. Player: per time-line frame the chase preview nearest its time and "
            "each sensor's latest image; white dashed boxes: the ground truth of labels.json "
            "(the tight box of a person's pixels); green boxes: the latest detections' boxes in "
            "that sensor (detections.json; the fusion's boxes are thermal ROIs, its depth "
            "clusters have none). What the loop did and why: docs/closed_loop.md.</p>" +
            player_script(players) + "</body></html>")
    out = os.path.join(args.demo, "index.html")
    write_atomic(out, page)
    for v in verdicts:
        print(html.unescape(v.replace("<b>", "").replace("</b>", "").replace("<br>", "\n")))
    print(f"open {out}")


if __name__ == "__main__":
    main()
