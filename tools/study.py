#!/usr/bin/env python3
"""The comparison study of the paper's Fig. 5: full simulated missions of each planner with each
camera, several runs each (one after the other: a mission uses both cores), then a table and a
plot of ground-truth coverage over mission time with a band per planner and camera.

    tools/swap study [--world W ...] [--planners swap,gbplanner,gbplanner_mod] [--camera level,gimbal]
                     [--runs N] [--duration S] [--sensor NAME] [--lidar-rate HZ]
                     [--odometry-drift 0,0.2,0.5,1] [--label-noise 0,5,15] [--out DIR] [--fresh] [--report-only]

Each run is a `tools/swap demo` report directory, OUT/<world>/<planner>-<camera>/run<k> (seed k);
a run whose summary.json exists is kept unless --fresh, so an interrupted study goes on where it
stopped. Written to OUT: study.json (every run and the aggregates), table.md, coverage-<world>.svg
and index.html (table and plots). The reachable share of each world and camera comes from
`swap_sim --describe`: coverage is also given as a share of what any camera position could see.
"""
import argparse
import csv
import html
import json
import os
import signal
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PLANNERS = ("swap", "gbplanner", "gbplanner_mod")
CAMERAS = ("gimbal", "level")
COLOURS = {"swap": "#1f77b4", "gbplanner": "#d62728", "gbplanner_mod": "#2ca02c"}
PALETTE = ("#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#ff7f0e")
THRESHOLDS = (50, 90, 95)


def parse_args():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--world", action="append", default=None,
                   help="world file (repeatable; default config/worlds/chemical_plant.yaml)")
    p.add_argument("--planners", default=",".join(PLANNERS), help="comma-separated, of " + ", ".join(PLANNERS))
    p.add_argument("--camera", default="level,gimbal", help="comma-separated, of " + ", ".join(CAMERAS))
    p.add_argument("--runs", type=int, default=5, help="runs per planner and camera (seeds 1..N)")
    p.add_argument("--duration", type=float, default=1850.0, help="mission seconds per run")
    p.add_argument("--sensor", default=None,
                   help="the range sensor of every run, as tools/swap demo --sensor (default: config/sensor.yaml); "
                        "the report then goes to out/study-<sensor> unless --out")
    p.add_argument("--lidar-rate", type=float, default=None,
                   help="range sensor frames per second in every run (default 2, a run takes about 3 min instead "
                        "of 7 at the paper sensor's 10 Hz, the same for every planner; with --sensor, the sensor's)")
    p.add_argument("--odometry-drift", default=None, metavar="PERCENTS",
                   help="a degradation axis: runs at each pose-estimate drift, %% of distance (e.g. 0,0.2,0.5,1)")
    p.add_argument("--label-noise", default=None, metavar="PERCENTS",
                   help="a degradation axis: runs at each share of semantic points mislabelled or unlabelled (e.g. 0,5,15)")
    p.add_argument("--out", default=None, help="report directory (default out/study, or out/study-<sensor>)")
    p.add_argument("--fresh", action="store_true", help="run again even where a run's report exists")
    p.add_argument("--report-only", action="store_true", help="no missions: aggregate the runs already there")
    p.add_argument("--bin", default=os.path.join(ROOT, "build/release/bin"))
    p.add_argument("--wall-timeout", type=float, default=1800.0, help="per run, as tools/swap demo")
    a = p.parse_args()
    a.world = a.world or [os.path.join(ROOT, "config/worlds/chemical_plant.yaml")]
    a.variants = variants(p, a)
    a.planners = split_choices(p, "--planners", a.planners, PLANNERS)
    a.camera = split_choices(p, "--camera", a.camera, CAMERAS)
    if a.runs < 1:
        p.error("--runs must be >= 1")
    if not a.duration > 0:
        p.error("--duration must be > 0")
    for w in a.world:
        if not os.path.isfile(w):
            p.error(f"--world {w}: no such file")
    return a


def split_choices(parser, flag, text, allowed):
    items = [x.strip() for x in text.split(",") if x.strip()]
    bad = [x for x in items if x not in allowed]
    if bad or not items:
        parser.error(f"{flag}: unknown {', '.join(bad) or '(empty)'}; choose from {', '.join(allowed)}")
    return list(dict.fromkeys(items))


def variants(parser, a):
    """The runs' conditions: (label, demo arguments); "" is the nominal one (no drift, the sensor's labels).
    Each degradation axis is varied alone, the other at its nominal value."""
    out = {"": []}
    for flag, text, name, unit in (("--odometry-drift", a.odometry_drift, "drift", "%"),
                                   ("--label-noise", a.label_noise, "labels", "%")):
        for item in (text.split(",") if text else []):
            try:
                v = float(item)
            except ValueError:
                parser.error(f"{flag}: '{item}' is not a number")
            if not 0 <= v <= 100:
                parser.error(f"{flag}: {v} is not within 0..100")
            if v > 0:
                out[f"{name} {v:g} {unit}"] = [flag, f"{v:g}"]
    return list(out.items())


def world_name(path):
    return os.path.splitext(os.path.basename(path))[0]


def run_dir(a, world, planner, camera, k, variant=""):
    condition = "-" + variant.replace(" %", "").replace(" ", "") if variant else ""  # "drift 0.5 %" -> -drift0.5
    return os.path.join(a.out, world_name(world), f"{planner}-{camera}{condition}", f"run{k}")


def run_missions(a):
    # Seed by seed: a study cut short still has about as many runs of every planner and camera.
    jobs = [(w, p, c, k, v) for k in range(1, a.runs + 1) for w in a.world for c in a.camera for p in a.planners
            for v, _ in a.variants]
    pending = [j for j in jobs if a.fresh or not os.path.exists(os.path.join(run_dir(a, *j), "summary.json"))]
    print(f"[study] {len(jobs)} runs, {len(jobs) - len(pending)} already there, {len(pending)} to fly; out: {a.out}",
          flush=True)
    walls = []
    extra = dict(a.variants)
    for i, (w, p, c, k, v) in enumerate(pending, 1):
        out = run_dir(a, w, p, c, k, v)
        eta = f", about {statistics.median(walls) * (len(pending) - i + 1) / 60:.0f} min left" if walls else ""
        print(f"[study] {i}/{len(pending)}: {world_name(w)} {p} {c} camera{', ' + v if v else ''} run {k}{eta}", flush=True)
        started = time.monotonic()
        cmd = [sys.executable, os.path.join(ROOT, "tools/demo.py"), "--bin", a.bin, "--world", w, "--planner", p,
               "--camera", c, "--seed", str(k), "--duration", str(a.duration), "--out", out, "--quiet",
               "--wall-timeout", str(a.wall_timeout)] \
            + (["--lidar-rate", str(a.lidar_rate)] if a.lidar_rate else []) + (["--sensor", a.sensor] if a.sensor else []) \
            + extra[v]
        demo = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            output, _ = demo.communicate()
        except KeyboardInterrupt:
            demo.terminate()  # the demo stops its services before it exits
            demo.wait()
            raise
        walls.append(time.monotonic() - started)
        lines = output.strip().splitlines()
        last = lines[-1] if lines else ""
        if demo.returncode != 0:
            # A failed run is reported (its whole error, which may quote a log) and left out; the
            # study goes on with the others.
            error = next((i for i, line in enumerate(lines) if line.startswith("[demo] error")), len(lines) - 1)
            why = "\n".join(lines[error:]) if lines else ""
            print(f"[study]   failed (exit {demo.returncode}): {why}", flush=True)
        else:
            print(f"[study]   {last.replace('[demo] ', '')}", flush=True)


def reachable_share(a, world, camera):
    """swap_sim --describe: the share of semantic area some collision-free camera pose sees."""
    cmd = [os.path.join(a.bin, "swap_sim"), "--world", world, "--describe"] + (["--gimbal", "0:0"] if camera == "level" else [])
    try:
        doc = json.loads(subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, check=True,
                                        text=True).stdout)
    except (OSError, subprocess.CalledProcessError, json.JSONDecodeError) as e:
        print(f"[study] warning: no reachable share for {world} ({camera}): {e}", file=sys.stderr)
        return None
    return {"percent": doc.get("reachable_percent"),
            "semantics": {str(s["id"]): s.get("reachable_percent") for s in doc.get("semantics", []) if "id" in s}}


def load_run(path):
    summary = json.load(open(os.path.join(path, "summary.json")))
    rows = list(csv.DictReader(open(os.path.join(path, "metrics.csv"))))
    curve = [(float(r["t"]), float(r["coverage_percent"])) for r in rows]
    return summary, curve


def mean_std(values):
    values = [v for v in values if v is not None]
    if not values:
        return None, None
    return statistics.fmean(values), (statistics.stdev(values) if len(values) > 1 else 0.0)


def sample(curve, t):
    """Coverage at mission time t (the last sample at or before it; coverage never decreases)."""
    value = 0.0
    for ct, cv in curve:
        if ct > t:
            break
        value = cv
    return value


def aggregate(a):
    groups = []
    for w in a.world:
        reach = {c: reachable_share(a, w, c) for c in a.camera}
        for c in a.camera:
            for p in a.planners:
                for v, _ in a.variants:
                    runs = []
                    for k in range(1, a.runs + 1):
                        d = run_dir(a, w, p, c, k, v)
                        if os.path.exists(os.path.join(d, "summary.json")) and os.path.exists(os.path.join(d, "metrics.csv")):
                            summary, curve = load_run(d)
                            runs.append({"run": k, "dir": os.path.relpath(d, a.out), "summary": summary, "curve": curve})
                    if runs:
                        groups.append(summarise(w, p, c, runs, reach.get(c), v))
    return groups


def summarise(world, planner, camera, runs, reach, variant=""):
    finals = [r["summary"]["final_coverage_percent"] for r in runs]
    g = {"world": world_name(world), "planner": planner + (f" ({variant})" if variant else ""), "camera": camera,
         "condition": variant, "runs": len(runs),
         "reachable_percent": reach["percent"] if reach else None}
    g["final_coverage_mean"], g["final_coverage_std"] = mean_std(finals)
    if g["reachable_percent"]:
        g["of_reachable_mean"] = 100.0 * g["final_coverage_mean"] / g["reachable_percent"]
    for t in THRESHOLDS:
        times = [r["summary"].get(f"time_to_{t}_percent_s") for r in runs]
        reached = [x for x in times if x is not None]
        g[f"time_to_{t}_mean_s"], _ = mean_std(reached)
        g[f"time_to_{t}_reached"] = len(reached)
    g["distance_mean_m"], _ = mean_std([r["summary"].get("distance_m") for r in runs])
    g["collisions_total"] = sum(int(r["summary"].get("collisions") or 0) for r in runs)
    g["wall_time_mean_s"], _ = mean_std([r["summary"].get("wall_time_s") for r in runs])
    per = {}
    for r in runs:
        for s in r["summary"].get("per_semantic") or []:
            per.setdefault(str(s["id"]), {"name": s.get("object"), "values": []})["values"].append(s["coverage_percent"])
    g["per_semantic"] = {}
    for sid, v in sorted(per.items(), key=lambda kv: int(kv[0])):
        mean, std = mean_std(v["values"])
        g["per_semantic"][sid] = {"name": v["name"], "mean": mean, "std": std,
                                  "reachable_percent": (reach or {}).get("semantics", {}).get(sid)}
    # swap's own estimate against the truth (demo.py estimate_errors): the worst over the runs.
    worst = [r["summary"].get("estimate_error_worst_points") for r in runs]
    worst = [w for w in worst if w is not None]
    g["estimate_error_worst_points"] = max(worst, key=abs) if worst else None
    g.update(scale(runs))
    g["tours_total"] = sum(int(r["summary"].get("tours") or 0) for r in runs)
    g["negative_gain_tours_total"] = sum(int(r["summary"].get("negative_gain_tours") or 0) for r in runs)
    g["end_reasons"] = [r["summary"].get("end_reason") for r in runs]
    g["run_finals"] = finals
    duration = max(r["curve"][-1][0] for r in runs if r["curve"]) if any(r["curve"] for r in runs) else 0.0
    grid = [i * 10.0 for i in range(int(duration // 10) + 1)]
    if grid[-1] < duration:
        grid.append(duration)  # the band ends where the runs do
    band = []
    for t in grid:
        vals = [sample(r["curve"], t) for r in runs]
        m, s = mean_std(vals)
        band.append((t, m, min(vals), max(vals), s))
    g["band"] = band
    return g


def scale(runs):
    """How the runs scale: explored volume, the planner's compute time per plan (median over the
    runs of each run's median and p95, by behaviour) and the peak memory per service (the worst run)."""
    out = {"explored_mean_m3": mean_std([r["summary"].get("explored_volume_m3") for r in runs])[0],
           "plan_compute_ms": {}, "peak_rss_mb": {}}
    for r in runs:
        for behaviour, v in (r["summary"].get("plan_compute_ms") or {}).items():
            out["plan_compute_ms"].setdefault(behaviour, {"median": [], "p95": []})
            out["plan_compute_ms"][behaviour]["median"].append(v["median"])
            out["plan_compute_ms"][behaviour]["p95"].append(v["p95"])
        for service, mb in (r["summary"].get("peak_rss_mb") or {}).items():
            out["peak_rss_mb"][service] = max(mb, out["peak_rss_mb"].get(service, 0.0))
    for v in out["plan_compute_ms"].values():
        v["median"], v["p95"] = statistics.median(v["median"]), statistics.median(v["p95"])
    onboard = [r["summary"].get("onboard_peak_rss_mb") for r in runs]
    out["onboard_peak_rss_mb"] = max((o for o in onboard if o is not None), default=None)
    return out


def fmt(v, digits=1, unit=""):
    return "–" if v is None else f"{v:.{digits}f}{unit}"


def table_markdown(groups):
    lines = ["| world | planner | camera | runs | final coverage [%] | of reachable [%] | t 50 % [s] | t 90 % [s] | "
             "t 95 % [s] | distance [m] | collisions | estimate - truth, worst [points] | tours (gain < 0) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for g in groups:
        def t(th):
            mean, n = g[f"time_to_{th}_mean_s"], g[f"time_to_{th}_reached"]
            return fmt(mean, 0) + ("" if n == g["runs"] else f" ({n}/{g['runs']})")
        lines.append(f"| {g['world']} | {g['planner']} | {g['camera']} | {g['runs']} | "
                     f"{fmt(g['final_coverage_mean'])} ± {fmt(g['final_coverage_std'])} | {fmt(g.get('of_reachable_mean'))} | "
                     f"{t(50)} | {t(90)} | {t(95)} | {fmt(g['distance_mean_m'], 0)} | {g['collisions_total']} | "
                     f"{'–' if g['estimate_error_worst_points'] is None else format(g['estimate_error_worst_points'], '+.1f')} | "
                     f"{g['tours_total']} ({g['negative_gain_tours_total']}) |")
    lines.append("")
    lines.append("Per semantic (ground truth, mean over runs; reachable share in brackets):")
    lines.append("")
    for g in groups:
        parts = [f"{v['name'] or sid} {fmt(v['mean'])} % ({fmt(v['reachable_percent'], 0)})" for sid, v in g["per_semantic"].items()]
        lines.append(f"- {g['world']} {g['planner']} {g['camera']}: " + ", ".join(parts))
    lines += ["", "Scale (planner compute per plan, median [p95] over the runs; peak resident memory, the worst run):", "",
              "| world | planner | camera | explored [m3] | exploration plan [ms] | inspection plan [ms] | "
              "mapping [MB] | planner [MB] | supervisor [MB] | meshing [MB] | onboard [MB] |",
              "|---|---|---|---|---|---|---|---|---|---|---|"]
    for g in groups:
        def plan(behaviour):
            v = g.get("plan_compute_ms", {}).get(behaviour)
            return "–" if not v else f"{v['median']:.0f} [{v['p95']:.0f}]"
        rss = g.get("peak_rss_mb", {})
        lines.append(f"| {g['world']} | {g['planner']} | {g['camera']} | {fmt(g.get('explored_mean_m3'), 0)} | "
                     f"{plan('exploration')} | {plan('inspection')} | "
                     + " | ".join(fmt(rss.get(s), 0) for s in ("mapping", "planner", "supervisor", "meshing"))
                     + f" | {fmt(g.get('onboard_peak_rss_mb'), 0)} |")
    return "\n".join(lines) + "\n"


def svg_plot(world, groups, duration):
    """Coverage over mission time, a mean line and a min-max band per planner and camera."""
    w, h, m = 760, 420, 56
    x = lambda t: m + (w - 2 * m) * t / max(duration, 1)
    y = lambda v: h - m - (h - 2 * m) * min(max(v, 0), 100) / 100
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
             f'<rect width="{w}" height="{h}" fill="white"/>',
             f'<text x="{w / 2}" y="20" text-anchor="middle" font-size="14">{html.escape(world)}: ground-truth '
             f'inspection coverage (mean, band min-max over runs)</text>']
    for v in (0, 25, 50, 75, 100):
        parts.append(f'<line x1="{m}" y1="{y(v):.1f}" x2="{w - m}" y2="{y(v):.1f}" stroke="#e5e5e5"/>'
                     f'<text x="{m - 6}" y="{y(v) + 4:.1f}" text-anchor="end">{v}</text>')
    step = 300 if duration > 900 else 60
    for t in range(0, int(duration) + 1, step):
        parts.append(f'<text x="{x(t):.1f}" y="{h - m + 16}" text-anchor="middle">{t}</text>')
    parts += [f'<line x1="{m}" y1="{h - m}" x2="{w - m}" y2="{h - m}" stroke="black"/>',
              f'<line x1="{m}" y1="{m}" x2="{m}" y2="{h - m}" stroke="black"/>',
              f'<text x="{w / 2}" y="{h - 14}" text-anchor="middle">mission time [s]</text>',
              f'<text x="16" y="{h / 2}" transform="rotate(-90 16 {h / 2})" text-anchor="middle">coverage [%]</text>']
    for i, g in enumerate(groups):
        colour = COLOURS.get(g["planner"], PALETTE[i % len(PALETTE)])  # a condition: its own colour
        dash = ' stroke-dasharray="6 4"' if g["camera"] == "level" else ""
        band = g["band"]
        upper = " ".join(f"{x(t):.1f},{y(hi):.1f}" for t, _, _, hi, _ in band)
        lower = " ".join(f"{x(t):.1f},{y(lo):.1f}" for t, _, lo, _, _ in reversed(band))
        parts.append(f'<polygon points="{upper} {lower}" fill="{colour}" fill-opacity="0.15" stroke="none"/>')
        line = " ".join(f"{x(t):.1f},{y(mean):.1f}" for t, mean, _, _, _ in band)
        parts.append(f'<polyline fill="none" stroke="{colour}" stroke-width="2"{dash} points="{line}"/>')
        ly = m + 8 + 18 * i
        # Top left: coverage starts low, so the curves leave that corner free.
        parts.append(f'<line x1="{m + 12}" y1="{ly}" x2="{m + 42}" y2="{ly}" stroke="{colour}" stroke-width="2"{dash}/>'
                     f'<text x="{m + 48}" y="{ly + 4}">{g["planner"]}, {g["camera"]} ({g["runs"]} runs)</text>')
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


def write_report(a, groups):
    os.makedirs(a.out, exist_ok=True)
    json.dump({"duration_s": a.duration, "groups": groups}, open(os.path.join(a.out, "study.json"), "w"), indent=1)
    table = table_markdown(groups)
    open(os.path.join(a.out, "table.md"), "w").write(table)
    body = [f"<h1>swap study</h1><p>{a.duration:.0f} s missions, seeds 1..{a.runs}. Coverage is the simulator's "
            "ground truth (paper Sec. V): the share of semantic surface seen at r_min and within theta_max.</p>"]
    for w in dict.fromkeys(g["world"] for g in groups):
        svg_name = f"coverage-{w}.svg"
        svg = svg_plot(w, [g for g in groups if g["world"] == w], a.duration)
        open(os.path.join(a.out, svg_name), "w").write(svg)
        body.append(f"<h2>{html.escape(w)}</h2>{svg}")
    rows = "".join("<tr>" + "".join(f"<td>{html.escape(c.strip())}</td>" for c in line.strip("|").split("|")) + "</tr>"
                   for line in table.splitlines()[2:] if line.startswith("|"))
    head = "".join(f"<th>{html.escape(c.strip())}</th>" for c in table.splitlines()[0].strip("|").split("|"))
    body.append(f"<h2>Table</h2><table border=1 cellspacing=0 cellpadding=4><tr>{head}</tr>{rows}</table>")
    body.append("<pre>" + html.escape(table.split("\n\n", 1)[1] if "\n\n" in table else "") + "</pre>")
    open(os.path.join(a.out, "index.html"), "w").write(
        "<!doctype html><meta charset=utf-8><title>swap study</title><body style='font-family:sans-serif'>" +
        "\n".join(body) + "</body>\n")
    print(table, end="")
    print(f"[study] report: {a.out}/index.html, table.md, study.json", flush=True)


def main():
    a = parse_args()
    if a.lidar_rate is None and not a.sensor:
        a.lidar_rate = 2.0
    a.out = os.path.abspath(a.out or os.path.join(ROOT, "out", "study" + (f"-{a.sensor}" if a.sensor else "")))
    if not a.report_only:
        run_missions(a)
    groups = aggregate(a)
    if not groups:
        print(f"[study] error: no finished runs under {a.out}", file=sys.stderr)
        return 1
    write_report(a, groups)
    return 0


def stop_on_sigterm(signum, frame):
    raise KeyboardInterrupt


if __name__ == "__main__":
    signal.signal(signal.SIGTERM, stop_on_sigterm)
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        print("[study] stopped; the runs finished so far are kept (run again to go on)", file=sys.stderr)
        sys.exit(130)
