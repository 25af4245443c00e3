#!/usr/bin/env python3
"""Runs a full simulated SWAP mission: every service as its own process over DDS, the simulator
as the robot, and writes a report directory.

    tools/swap demo [--world W] [--planner swap|gbplanner|gbplanner_mod] [--camera gimbal|level]
                    [--duration S] [--seed N] [--out DIR] [--real-time-factor F]

Report (in --out): summary.json, metrics.csv (ground-truth coverage over mission time),
coverage.csv (explored volume and mesh coverage), coverage.svg, meshes/*.ply (faces coloured by
best viewing distance), map.bt, path.csv, timeline.csv, logs/.
"""
import argparse
import csv
import json
import os
import re
import signal
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Every service restores its state from its state directory, so the demo restarts whichever dies,
# as the units' Restart=on-failure does (here at most MAX_RESTARTS times each);
# the supervisor holds the vehicle while one it needs is gone.
MAX_RESTARTS = 3


def parse_args():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--world", default=os.path.join(ROOT, "config/worlds/chemical_plant.yaml"))
    p.add_argument("--planner", default="swap", choices=["swap", "gbplanner", "gbplanner_mod"])
    p.add_argument("--camera", default="gimbal", choices=["gimbal", "level"],
                   help="gimbal: config/sim.yaml's pitch gimbal; level: the paper's fixed level camera")
    p.add_argument("--vehicle", default="sim", choices=["sim", "px4"],
                   help="sim: the simulator flies the paths; px4: an emulated PX4 flown by swap_vehicle_px4")
    p.add_argument("--duration", type=float, default=1850.0, help="mission seconds (default 1850)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--out", default=None, help="report directory (default out/<planner>-<world>)")
    p.add_argument("--real-time-factor", type=float, default=0.0,
                   help="simulated seconds per wall second; 0 = as fast as the services keep up")
    p.add_argument("--lidar-rate", type=float, default=None,
                   help="range sensor frames per second (default: the sensor's, 10 Hz for the paper's; a 1850 s mission then takes "
                        "about 7 min of wall time on 2 cores, the mapping service's CPU the limit; 2 Hz about 3 min)")
    p.add_argument("--sensor", default=None,
                   help="the range sensor of the simulator, mapping and planner: a preset of config/sensors/ "
                        "(os0-128, os1-64, vlp-16, mid-360, d455) or a file (default: config/sensor.yaml, the paper's)")
    p.add_argument("--odometry-drift", type=float, default=None,
                   help="the pose estimate's drift in %% of the distance flown (config/sim.yaml odometry; default 0)")
    p.add_argument("--label-noise", type=float, default=None,
                   help="%% of semantic points the segmentation gets wrong, half unlabelled, half mislabelled "
                        "(default: the sensor's, 0 for the paper's)")
    p.add_argument("--foxglove-port", type=int, default=int(os.environ.get("SWAP_FOXGLOVE_PORT", "8765")),
                   help="swap_foxglove's WebSocket port on 127.0.0.1, for Foxglove (0: any free port; "
                        "default $SWAP_FOXGLOVE_PORT, else 8765; -1: do not start it)")
    p.add_argument("--bin", default=os.path.join(ROOT, "build/release/bin"))
    p.add_argument("--quiet", action="store_true", help="no live progress line")
    p.add_argument("--wall-timeout", type=float, default=1800.0, help="give up after this many wall seconds")
    return p.parse_args()


class Services:
    def __init__(self, out, env):
        self.out = out
        self.env = env
        self.procs = {}
        self.argv = {}
        self.restarts = {}
        self.restart_events = []  # what died, how and when, for summary.json
        self.peaks = {}  # peak resident memory per service at mission end [MB]
        os.makedirs(os.path.join(out, "logs"), exist_ok=True)

    def start(self, name, argv):
        log = open(os.path.join(self.out, "logs", f"{name}.log"), "a")
        self.argv[name] = argv
        self.procs[name] = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, env=self.env,
                                            stdin=subprocess.DEVNULL)

    def restart(self, name, wall_s):
        """As systemd's Restart=on-failure: the service restores its state from its state dir."""
        # No `fastdds shm clean` here: under the running participants it crashes them.
        self.restarts[name] = self.restarts.get(name, 0) + 1
        self.restart_events.append({"service": name, "exit_code": self.procs[name].returncode,
                                    "wall_s": round(wall_s, 1)})
        self.start(name, self.argv[name])

    def wait_ready(self, name, timeout=120):
        path = os.path.join(self.out, "logs", f"{name}.log")
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.procs[name].poll() is not None:
                raise RuntimeError(f"{name} exited with {self.procs[name].returncode} (see {path})")
            with open(path, errors="replace") as f:
                if "] ready" in f.read():
                    return
            time.sleep(0.1)
        raise RuntimeError(f"{name} not ready after {timeout} s (see {path})")

    def dead(self):
        return [n for n, p in self.procs.items() if p.poll() is not None]

    def peak_rss_mb(self):
        """Each running service's peak resident memory so far (VmHWM, since its last exec), in MB."""
        peaks = {}
        for name, proc in self.procs.items():
            try:
                with open(f"/proc/{proc.pid}/status") as f:
                    kb = next(int(line.split()[1]) for line in f if line.startswith("VmHWM:"))
                peaks[name] = round(kb / 1024, 1)
            except (OSError, StopIteration, ValueError):
                pass  # ended, or not readable here
        return peaks

    def stop(self, names=None):
        names = names or list(self.procs)
        for n in names:
            if self.procs[n].poll() is None:
                self.procs[n].send_signal(signal.SIGTERM)
        for n in names:
            try:
                self.procs[n].wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.procs[n].kill()
                self.procs[n].wait()


def threshold_times(rows, key):
    out = {}
    for target in (50, 90, 95):
        hit = next((float(r["t"]) for r in rows if float(r[key]) >= target), None)
        out[f"time_to_{target}_percent_s"] = hit
    return out


def svg_plot(path, series, duration):
    """Coverage [%] and explored volume [m^3] over mission time, one SVG, no dependencies."""
    w, h, m = 720, 360, 50
    def poly(points, ymax, colour):
        if not points:
            return ""
        pts = " ".join(f"{m + (w - 2 * m) * t / max(duration, 1):.1f},{h - m - (h - 2 * m) * min(v / ymax, 1):.1f}"
                       for t, v in points)
        return f'<polyline fill="none" stroke="{colour}" stroke-width="2" points="{pts}"/>'
    vol = series.get("explored_volume_m3", [])
    vmax = max([v for _, v in vol] + [1])
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
             f'<rect width="{w}" height="{h}" fill="white"/>',
             f'<line x1="{m}" y1="{h - m}" x2="{w - m}" y2="{h - m}" stroke="black"/>',
             f'<line x1="{m}" y1="{m}" x2="{m}" y2="{h - m}" stroke="black"/>',
             f'<text x="{w / 2}" y="{h - 15}" text-anchor="middle">mission time [s] (0 - {duration:.0f})</text>',
             f'<text x="15" y="{m - 10}">coverage [%] (0 - 100)</text>',
             f'<text x="{w - m}" y="{m - 10}" text-anchor="end" fill="#d62728">explored volume [m3] (0 - {vmax:.0f})</text>',
             poly(series.get("coverage_percent", []), 100, "#1f77b4"),
             poly(vol, vmax, "#d62728")]
    for y in (25, 50, 75, 100):
        yy = h - m - (h - 2 * m) * y / 100
        parts.append(f'<line x1="{m}" y1="{yy:.1f}" x2="{w - m}" y2="{yy:.1f}" stroke="#ddd"/>'
                     f'<text x="{m - 5}" y="{yy + 4:.1f}" text-anchor="end">{y}</text>')
    parts.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(parts))


def main():
    a = parse_args()
    world_name = os.path.splitext(os.path.basename(a.world))[0]
    out = os.path.abspath(a.out or os.path.join(ROOT, "out", f"{a.planner}-{world_name}"))
    os.makedirs(out, exist_ok=True)
    for sub in ("state", "sim"):
        subprocess.run(["rm", "-rf", os.path.join(out, sub)], check=False)
    env = dict(os.environ, SWAP_CLOCK="sim", SWAP_DOMAIN_ID=os.environ.get("SWAP_DOMAIN_ID", str(201 + os.getpid() % 30)))
    # No `fastdds shm clean`: it crashes any participant running on this machine (a test, another
    # demo); tools/swap runs it where nothing else can be running.
    b = lambda name: os.path.join(a.bin, name)
    s = Services(out, env)
    started = time.monotonic()
    print(f"[demo] {a.planner} in {a.world} for {a.duration:.0f} mission seconds, report in {out}", flush=True)
    try:
        sensor = ["--sensor", a.sensor] if a.sensor else []  # one sensor for all three that read it
        s.start("mapping", [b("swap_mapping"), "--world", a.world, "--state-dir", f"{out}/state/mapping",
                            "--export-bt", f"{out}/map.bt"] + sensor)
        s.start("meshing", [b("swap_meshing"), "--state-dir", f"{out}/state/meshing"] + sensor)
        s.start("planner", [b("swap_planner"), "--mode", a.planner] + sensor)
        supervisor = [b("swap_supervisor"), "--auto-start", "--duration", str(a.duration), "--state-dir",
                      f"{out}/state/supervisor"]
        if a.planner != "swap":
            supervisor.append("--exploration-only")
        s.start("supervisor", supervisor)
        if a.vehicle == "px4":  # the vehicle bridge, flying swap_sim's emulated PX4 over PX4's DDS topics
            s.start("vehicle_px4", [b("swap_vehicle_px4"), "--bounds-world", a.world])
        if a.foxglove_port >= 0:  # the live view for Foxglove (open connection, Foxglove WebSocket)
            s.start("foxglove", [b("swap_foxglove"), "--port", str(a.foxglove_port)])
        for n in ("mapping", "meshing", "planner", "supervisor") + (("vehicle_px4",) if a.vehicle == "px4" else ()) \
                + (("foxglove",) if a.foxglove_port >= 0 else ()):
            s.wait_ready(n)
        if a.foxglove_port >= 0:
            url = re.search(r"Foxglove WebSocket server on (ws://\S+)", open(os.path.join(out, "logs", "foxglove.log")).read())
            print(f"[demo] Foxglove: open connection, Foxglove WebSocket, {url.group(1) if url else '?'}", flush=True)
        s.start("sim", [b("swap_sim"), "--world", a.world, "--duration", str(a.duration + 60), "--out",
                        f"{out}/sim", "--seed", str(a.seed), "--real-time-factor", str(a.real_time_factor),
                        "--state-dir", f"{out}/state/sim"] + sensor
                + (["--odometry-drift", str(a.odometry_drift)] if a.odometry_drift is not None else [])
                + (["--label-noise", str(a.label_noise / 100)] if a.label_noise is not None else [])
                + (["--lidar-rate", str(a.lidar_rate)] if a.lidar_rate is not None else [])
                + (["--gimbal", "0:0"] if a.camera == "level" else [])
                + (["--vehicle", "px4"] if a.vehicle == "px4" else []))
        s.wait_ready("sim")
        # swapctl watch ends when the mission status says done or aborted.
        watch_out = open(os.path.join(out, "logs", "watch.log"), "w") if a.quiet else None
        watch = subprocess.Popen([b("swapctl"), "watch", "--until-done"] + (["--plain"] if a.quiet else []),
                                 env=env, stdout=watch_out)
        deadline = time.monotonic() + a.wall_timeout
        while watch.poll() is None:
            for name in s.dead():
                code = s.procs[name].returncode
                # Exit 0 is a service that ended by itself (the simulator at its duration); 2 a
                # config error, which a restart would only repeat.
                if code not in (0, 2) and s.restarts.get(name, 0) < MAX_RESTARTS:
                    print(f"[demo] {name} died (exit {code}): restarting it", flush=True)
                    s.restart(name, time.monotonic() - started)
                    continue
                watch.kill()
                raise RuntimeError(f"{name} ended during the mission (exit {code}, see {out}/logs)")
            if time.monotonic() > deadline:
                watch.kill()
                raise RuntimeError(f"mission not done after {a.wall_timeout:.0f} s wall (see {out}/logs)")
            time.sleep(0.5)
        s.peaks = s.peak_rss_mb()
        subprocess.run([b("swapctl"), "export", out, "--timeout", "30"], env=env, check=False,
                       stdout=open(os.path.join(out, "logs", "export.log"), "w"), stderr=subprocess.STDOUT)
    finally:
        s.stop()
    wall = time.monotonic() - started
    for name, proc in sorted(s.procs.items()):
        if proc.returncode != 0:  # a crash or a hang in teardown: the report may lack its part
            print(f"[demo] warning: {name} exited with {proc.returncode} when stopped (see {out}/logs/{name}.log)",
                  file=sys.stderr, flush=True)
    if not os.path.exists(os.path.join(out, "sim", "summary.json")):
        # The simulator writes it as it stops; without it there is no report, only its log to tell why.
        raise RuntimeError(f"the simulator wrote no summary (exit {s.procs['sim'].returncode}); "
                           f"the end of {out}/logs/sim.log:\n" + log_tail(os.path.join(out, "logs", "sim.log")))
    report(a, out, wall, s)


ONBOARD = ("mapping", "planner", "supervisor")  # what flies on the robot; meshing may run on the ground
COMPUTE = re.compile(r"(\w+) (\d+) plans, median (\d+), p95 (\d+), max (\d+)")


def plan_compute_ms(planner_log):
    """The planner's compute time per behaviour from its last 'plan compute [ms]:' line (at stop)."""
    try:
        lines = [line for line in open(planner_log, errors="replace") if "plan compute [ms]:" in line]
    except OSError:
        return None
    if not lines:
        return None
    return {m.group(1): {"plans": int(m.group(2)), "median": int(m.group(3)), "p95": int(m.group(4)),
                         "max": int(m.group(5))} for m in COMPUTE.finditer(lines[-1])}


def log_tail(path, lines=8):
    with open(path, errors="replace") as f:
        return "".join(f.readlines()[-lines:])


def estimate_errors(truth, own):
    """swap's own estimate of each semantic's inspected share (the supervisor's, by its mesh)
    minus the simulator's ground truth, in points; the planner never sees the truth."""
    true = {int(s["id"]): s["coverage_percent"] for s in truth or [] if "id" in s}
    errors = {str(s["id"]): round(100.0 * s["mesh_coverage"] - true[int(s["id"])], 1)
              for s in own or [] if int(s.get("id", -1)) in true}
    worst = max(errors.values(), key=abs) if errors else None
    return {"estimate_error_points": errors, "estimate_error_worst_points": worst}


def report(a, out, wall, services):
    sim_summary = json.load(open(os.path.join(out, "sim", "summary.json")))
    rows = list(csv.DictReader(open(os.path.join(out, "sim", "metrics.csv"))))
    os.replace(os.path.join(out, "sim", "metrics.csv"), os.path.join(out, "metrics.csv"))
    cov_rows = list(csv.DictReader(open(os.path.join(out, "coverage.csv")))) if os.path.exists(
        os.path.join(out, "coverage.csv")) else []
    timeline = list(csv.DictReader(open(os.path.join(out, "timeline.csv")))) if os.path.exists(
        os.path.join(out, "timeline.csv")) else []
    status = {}
    if os.path.exists(os.path.join(out, "logs", "supervisor.log")):
        status["supervisor_log"] = "logs/supervisor.log"
    summary = {
        "planner": a.planner,
        "camera": a.camera,
        "vehicle": a.vehicle,
        "world": a.world,
        "seed": a.seed,
        "duration_s": a.duration,
        "wall_time_s": round(wall, 1),
        "final_coverage_percent": round(sim_summary.get("coverage_percent", 0), 2),
        **threshold_times(rows, "coverage_percent"),
        "explored_volume_m3": float(cov_rows[-1]["explored_volume_m3"]) if cov_rows else None,
        "distance_m": sim_summary.get("distance_m"),
        "collisions": sim_summary.get("collisions"),
        "geofence_violations": sim_summary.get("geofence_violations"),
        "px4": sim_summary.get("px4"),
        # Ground truth per semantic, from the simulator (the supervisor's estimates: "semantics").
        "per_semantic": sim_summary.get("semantics"),
        "mode_changes": len(timeline),
        "service_restarts": services.restarts,
        "restart_events": services.restart_events,
        # Where the simulator's wall time went: casting scans, and waiting for the services it
        # keeps in step with (unpaced, the slowest of them sets the pace).
        "sim_wall_s": {k: round(v, 1) for k, v in (sim_summary.get("wall_s") or {}).items()},
        # Scale: peak memory per service at the mission's end and the planner's compute time per
        # plan, by behaviour.
        "peak_rss_mb": services.peaks,
        "onboard_peak_rss_mb": round(sum(v for k, v in services.peaks.items() if k in ONBOARD), 1)
        if services.peaks else None,
        "plan_compute_ms": plan_compute_ms(os.path.join(out, "logs", "planner.log")),
        **status,
    }
    mission = os.path.join(out, "mission.json")
    if os.path.exists(mission):
        m = json.load(open(mission))
        summary["compute_time_s_by_behaviour"] = m.get("compute_time_s_by_behaviour")
        summary["planner_compute_time_s"] = m.get("planner_compute_time_s")
        summary["final_mode"] = m.get("mode")
        summary["semantics"] = m.get("semantics")
        summary["end_reason"] = m.get("end_reason")
        summary.update(estimate_errors(summary["per_semantic"], summary["semantics"]))
        # Tours the supervisor scored by the share before and after: one that ended lower lost marks
        # (or its mesh grew by more than the tour inspected).
        summary["tours"] = sum(int(s.get("tours", 0)) for s in m.get("semantics") or [])
        summary["negative_gain_tours"] = sum(int(s.get("negative_gain_tours", 0)) for s in m.get("semantics") or [])
        # Real time: each service's lag behind the sensor (mission clock from a sample's stamp to
        # the end of the service's work on it) and the simulated seconds flown per wall second.
        summary["sensor_lag_s"] = {name: {"mean": v["sensor_lag_mean_s"], "max": v["sensor_lag_max_s"],
                                          "samples": v["lag_samples"]}
                                   for name, v in (m.get("services") or {}).items() if v.get("lag_samples")}
        if m.get("mission_time_s"):
            summary["real_time_factor_achieved"] = round(m["mission_time_s"] / max(wall, 1e-9), 3)
    json.dump(summary, open(os.path.join(out, "summary.json"), "w"), indent=2)
    series = {"coverage_percent": [(float(r["t"]), float(r["coverage_percent"])) for r in rows],
              "explored_volume_m3": [(float(r["mission_time_s"]), float(r["explored_volume_m3"])) for r in cov_rows]}
    svg_plot(os.path.join(out, "coverage.svg"), series, a.duration)
    print(f"[demo] done in {wall:.0f} s wall: coverage {summary['final_coverage_percent']:.1f} %, "
          f"explored {summary['explored_volume_m3'] or 0:.0f} m3, distance {summary['distance_m'] or 0:.0f} m, "
          f"collisions {summary['collisions']}; report: {out}/summary.json", flush=True)
    if summary.get("estimate_error_points"):
        print("[demo] own estimate minus ground truth per semantic [points]: "
              + ", ".join(f"{k} {v:+.1f}" for k, v in summary["estimate_error_points"].items())
              + f"; worst {summary['estimate_error_worst_points']:+.1f}", flush=True)
    waits = {k[len("waiting_for_"):]: v for k, v in summary["sim_wall_s"].items() if k.startswith("waiting_for_")}
    if waits:
        print("[demo] the simulator waited " + ", ".join(f"{v:.0f} s for {k}" for k, v in sorted(waits.items())), flush=True)
    if a.real_time_factor > 0 and summary.get("sensor_lag_s"):
        period = 1.0 / sim_summary["lidar_rate_hz"]
        lags = ", ".join(f"{n} {v['mean'] * 1e3:.0f} ms mean / {v['max'] * 1e3:.0f} ms max"
                         for n, v in sorted(summary["sensor_lag_s"].items()))
        print(f"[demo] lag behind the lidar (scan period {period * 1e3:.0f} ms): {lags}; "
              f"real-time factor achieved {summary.get('real_time_factor_achieved')}", flush=True)


def stop_on_sigterm(signum, frame):
    # SIGTERM (a study or a user stopping the demo) unwinds like Ctrl-C: the services are stopped.
    raise KeyboardInterrupt


if __name__ == "__main__":
    signal.signal(signal.SIGTERM, stop_on_sigterm)
    try:
        main()
    except (RuntimeError, FileNotFoundError) as e:
        print(f"[demo] error: {e}", file=sys.stderr)
        sys.exit(1)
    except KeyboardInterrupt:
        print("[demo] stopped: services stopped, no report", file=sys.stderr)
        sys.exit(130)
