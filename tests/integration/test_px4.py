"""A SWAP mission flown through PX4's DDS interface: swap_sim emulates a PX4 v1.16 autopilot
(`--vehicle px4`) and swap_vehicle_px4 flies it, every service a separate process on one DDS
domain. The vehicle starts landed and disarmed; the supervisor's start takes it off, the mission
ends with a landing.

    test_px4.py --bin DIR --world W [--fault ROW] [--min-coverage 85]

Rows (--fault), each a failsafe of the fault matrix:
  none             the mission completes: coverage, no collision, no geofence violation, one
                   offboard entry, no setpoint after PX4 left offboard, took off and landed
  bridge_stall     the bridge is stopped (SIGSTOP) for 1.5 s of wall time mid-flight, as a process
                   starved of CPU on a loaded machine: simulated time waits for it, so no
                   failsafe, no collision, the mission completes
  bridge_kill      the bridge is SIGKILLed mid-flight: PX4 takes its offboard-loss action within
                   COM_OF_LOSS_T + 0.5 s; a restarted bridge does not re-enter offboard by itself
                   (the mission pauses); an operator's resume flies the mission to its end
  takeover         a pilot takes over: the mission pauses within 1 s and no setpoint follows
  arming_denied    PX4 denies arming: the start fails with the ack's answer
  odometry_stale   PX4's odometry stops for 2 s: the bridge holds, then the mission goes on
  odometry_nan     PX4's odometry turns NaN for 2 s: the same
  ekf_reset        PX4's EKF resets its local frame mid-flight: no jump, the mission completes
  layout_mismatch  the firmware is v1.15: the bridge refuses to fly and names the topic
"""
import argparse
import csv
import json
import os
import re
import signal
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import ProcessGroup, TestFailure, check, config_copy, run  # noqa: E402

ROWS = ["none", "bridge_stall", "bridge_kill", "takeover", "arming_denied", "odometry_stale", "odometry_nan", "ekf_reset",
        "layout_mismatch"]
parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--world", required=True)
parser.add_argument("--fault", choices=ROWS, default="none")
parser.add_argument("--duration", type=float, default=None,
                    help="[s] mission budget (default 600; bridge_kill 1500: the pause until the operator's resume "
                         "runs at the unpaced simulator's speed and counts against the budget)")
parser.add_argument("--min-coverage", type=float, default=85, help="[%%] ground truth at the end")
parser.add_argument("--fault-at", type=float, default=20, help="[s sim] after the takeoff, when the emulated PX4's fault begins")
args = parser.parse_args()
if args.duration is None:
    args.duration = 1500 if args.fault == "bridge_kill" else 600
b = lambda name: os.path.join(args.bin, name)
COM_OF_LOSS_T = 1.0


def sim_config(out, **faults):
    """swap_sim's shipped config with keys of its px4 section replaced (each key is unique there)."""
    with open(os.path.join(args.bin, "..", "share", "swap", "sim.yaml")) as f:
        text = f.read()
    for key, value in faults.items():
        text, n = re.subn(rf"^(\s+){re.escape(key)}:[^#\n]*", rf"\g<1>{key}: {value} ", text, flags=re.M)
        if n != 1:
            raise TestFailure(f"sim.yaml has no single key {key}")
    path = os.path.join(out, "sim.yaml")
    with open(path, "w") as f:
        f.write(text)
    return path


def summary_of(out):
    with open(f"{out}/sim/summary.json") as f:
        return json.load(f)


def events(summary, text):
    return [e["t"] for e in summary["px4"]["events"] if text in e["event"]]


def start(group, out, sim_faults=None, auto_start=True, sim_release=None):
    """The services, the bridge, then the simulator; returns the processes by name."""
    supervisor = [b("swap_supervisor"), "--duration", str(args.duration), "--config",
                  config_copy(args.bin, "supervisor", out, hold_timeout_s=300)]
    services = {
        "mapping": [b("swap_mapping"), "--world", args.world],
        "meshing": [b("swap_meshing")],
        "planner": [b("swap_planner")],
        "supervisor": supervisor + (["--auto-start"] if auto_start else []),
        "bridge": [b("swap_vehicle_px4"), "--bounds-world", args.world],
    }
    procs = {n: group.start(n, argv, exits_by_itself=(n == "bridge")) for n, argv in services.items()}
    for p in procs.values():
        group.wait_for_output(p, "ready", timeout=60)
    sim = [b("swap_sim"), "--world", args.world, "--duration", str(args.duration + 120), "--out", f"{out}/sim",
           "--real-time-factor", "0", "--lidar-rate", "2", "--vehicle", "px4"]
    if sim_faults:
        sim += ["--config", sim_config(out, **sim_faults)]
    if sim_release:
        sim += ["--px4-release", sim_release]
    procs["sim"] = group.start("sim", sim, exits_by_itself=True)
    group.wait_for_output(procs["sim"], "ready", timeout=60)
    return procs


def finish(group, procs, out, min_coverage):
    group.wait_for_output(procs["supervisor"], "mission done", timeout=600)
    group.wait_for_output(procs["sim"], "disarmed: landed", timeout=60)  # on_mission_end: land
    group.kill(procs["sim"], signal.SIGTERM)
    group.expect_exit(procs["sim"], 0, timeout=30)
    s = summary_of(out)
    ended = procs["supervisor"].output().split("mission done")[1].splitlines()[0].strip(": ")
    print(f"px4 {args.fault}: coverage {s['coverage_percent']:.1f} %, collisions {s['collisions']}, geofence "
          f"violations {s['geofence_violations']}, distance {s['distance_m']:.0f} m, PX4 {s['px4']['release']}: "
          f"{s['px4']['offboard_entries']} offboard entries, {s['px4']['failsafes']} failsafes; {ended}", flush=True)
    where = [line.split("] ")[-1] for line in procs["sim"].output().splitlines() if "collision at" in line]
    check(s["collisions"] == 0, f"{s['collisions']} collisions: {'; '.join(where[:3])}")
    check(s["geofence_violations"] == 0, f"{s['geofence_violations']} geofence violations")
    check(s["coverage_percent"] >= min_coverage, f"coverage {s['coverage_percent']:.1f} % < {min_coverage} %")
    check(events(s, "took off") and events(s, "landed"), "no takeoff or no landing in the emulated PX4's events")
    return s


def exported(group, out):
    """The mission as swapctl exports it: mission.json, and the mode changes of timeline.csv."""
    export = group.start("export", [b("swapctl"), "export", f"{out}/report", "--timeout", "20"], exits_by_itself=True)
    group.expect_exit(export, 0, timeout=60)
    with open(f"{out}/report/mission.json") as f:
        mission = json.load(f)
    with open(f"{out}/report/timeline.csv") as f:
        timeline = list(csv.DictReader(f))
    return mission, timeline


def test():
    with ProcessGroup(f"px4_{args.fault}", env={"SWAP_CLOCK": "sim"}) as group:
        out = group.dir
        fault = args.fault
        if fault == "layout_mismatch":
            procs = start(group, out, sim_release="v1.15")
            group.expect_exit(procs["bridge"], 2, timeout=60)
            log = procs["bridge"].output()
            check("refusing to fly" in log and "fmu/out/vehicle_status differs from px4_release v1.16" in log,
                  "the bridge did not refuse naming fmu/out/vehicle_status")
            print("px4 layout_mismatch: " + log.split("refusing to fly: ")[1].splitlines()[0], flush=True)
            return
        if fault == "arming_denied":
            procs = start(group, out, sim_faults={"deny_arming": "true"}, auto_start=False)
            group.wait_for_output(procs["bridge"], "waiting for PX4 -> idle", timeout=60)
            # The supervisor takes a start only from a live vehicle: once it has heard the bridge.
            group.wait_for_output(procs["supervisor"], "swap_vehicle_px4 heartbeat seen", timeout=60)
            cmd = group.start("start", [b("swapctl"), "start", "--timeout", "30"], exits_by_itself=True)
            group.expect_exit(cmd, 1, timeout=60)
            check("PX4 answered DENIED to ARM_DISARM (arm)" in cmd.output(),
                  f"swapctl start did not report PX4's answer: {cmd.output().strip()}")
            print("px4 arming_denied: " + cmd.output().strip(), flush=True)
            group.kill(procs["sim"], signal.SIGTERM)
            group.expect_exit(procs["sim"], 0, timeout=30)
            check(not events(summary_of(out), "armed in"), "the emulated PX4 was armed")
            return
        faults = {
            "takeover": {"takeover_at_s": args.fault_at},
            "odometry_stale": {"odometry_stop_at_s": args.fault_at},
            "odometry_nan": {"odometry_nan_at_s": args.fault_at},
            "ekf_reset": {"ekf_reset_at_s": args.fault_at},
        }.get(fault)
        procs = start(group, out, sim_faults=faults)
        group.wait_for_output(procs["supervisor"], "mission started", timeout=120)
        if fault == "none":
            s = finish(group, procs, out, args.min_coverage)
            check(s["px4"]["offboard_entries"] == 1, f"{s['px4']['offboard_entries']} offboard entries")
            check(s["px4"]["setpoints_while_released"] == 0, "setpoints while PX4 was out of offboard")
        elif fault in ("odometry_stale", "odometry_nan"):
            group.wait_for_output(procs["bridge"], "holding: odometry", timeout=300)
            group.wait_for_output(procs["bridge"], "odometry back", timeout=60)
            finish(group, procs, out, args.min_coverage)
        elif fault == "ekf_reset":
            group.wait_for_output(procs["bridge"], "PX4 reset its estimate", timeout=300)
            finish(group, procs, out, args.min_coverage)
        elif fault == "takeover":
            takeover(group, procs, out)
        elif fault == "bridge_kill":
            bridge_kill(group, procs, out)
        elif fault == "bridge_stall":
            bridge_stall(group, procs, out)


def bridge_stall(group, procs, out):
    group.wait_for_output(procs["supervisor"], "mode inspection", timeout=300)  # flying viewpoint tours
    procs["bridge"].popen.send_signal(signal.SIGSTOP)
    time.sleep(1.5)
    procs["bridge"].popen.send_signal(signal.SIGCONT)
    time.sleep(1)
    check("offboard lost" not in procs["sim"].output(), "PX4 lost offboard while the bridge was stalled")
    s = finish(group, procs, out, args.min_coverage)
    print(f"px4 bridge_stall: {s['px4']['failsafes']} failsafes, {s['px4']['offboard_entries']} offboard entries, "
          f"longest setpoint interval {s['px4']['setpoint_interval_ms']['max']:.0f} ms", flush=True)
    check(s["px4"]["failsafes"] == 0, f"{s['px4']['failsafes']} failsafes: time ran on without the stalled bridge")
    check(s["px4"]["offboard_entries"] == 1, f"{s['px4']['offboard_entries']} offboard entries")


def takeover(group, procs, out):
    group.wait_for_output(procs["sim"], "(pilot takeover)", timeout=300)
    group.wait_for_output(procs["supervisor"], "the vehicle is suspended: a pilot took over", timeout=30)
    time.sleep(3)  # the bridge must stay silent
    mission, timeline = exported(group, out)
    group.kill(procs["sim"], signal.SIGTERM)
    group.expect_exit(procs["sim"], 0, timeout=30)
    s = summary_of(out)
    took_over = events(s, "(pilot takeover)")[0]
    paused = [float(m["mission_time_s"]) for m in timeline if "vehicle suspended" in m["reason"]]
    check(paused, f"no pause in the mission's timeline: {timeline[-3:]}")
    delay = paused[0] - took_over
    print(f"px4 takeover: at t={took_over:.2f} s, the mission paused {delay:.2f} s later; "
          f"{s['px4']['setpoints_while_released']} setpoints after (the last "
          f"{s['px4']['last_setpoint_after_release_s']:.2f} s after); mode {mission['mode']}", flush=True)
    check(mission["mode"] == "paused", f"mode {mission['mode']}, not paused")
    # Both times are on the simulated clock, stamped one simulation step (20 ms) apart at most: the
    # emulated PX4 stamps the takeover at the end of the step in which it happens, the supervisor
    # its pause with the clock it last received, from the start of that step.
    check(-0.05 <= delay <= 1.0, f"the mission paused {delay:.2f} s after the takeover (not within 0..1 s)")
    # Setpoints the bridge wrote before PX4's status reached it still arrive (PX4 ignores them out
    # of offboard); simulated time runs at most lockstep_lead_s (0.1 s) past each, so a bridge that
    # stops at once has its last one in within two leads and a step. A bridge that kept on does not.
    late = s["px4"]["last_setpoint_after_release_s"]
    check(late <= 0.25, f"setpoints until {late:.2f} s after the takeover: the bridge did not stop")


def bridge_kill(group, procs, out):
    group.wait_for_output(procs["supervisor"], "mode hole_coverage", timeout=300)  # well into the flight
    group.kill(procs["bridge"])
    group.wait_for_output(procs["sim"], "offboard lost", timeout=60)
    bridge = group.start("bridge-2", [b("swap_vehicle_px4"), "--bounds-world", args.world])
    group.wait_for_output(bridge, "suspended: PX4 is armed", timeout=60)
    group.wait_for_output(procs["supervisor"], "the vehicle is suspended", timeout=60)
    time.sleep(2)
    check(procs["sim"].output().count("-> OFFBOARD") == 1, "the restarted bridge re-entered offboard by itself")
    resume = group.start("resume", [b("swapctl"), "resume", "--timeout", "30"], exits_by_itself=True)
    group.expect_exit(resume, 0, timeout=60)
    group.wait_until(lambda: procs["sim"].output().count("-> OFFBOARD") == 2, 120, "offboard again after the resume")
    procs["bridge"] = bridge
    s = finish(group, procs, out, args.min_coverage)
    delays = s["px4"]["failsafe_delays_s"]
    check(len(delays) == 1, f"{len(delays)} offboard failsafes")
    print(f"px4 bridge_kill: PX4 took its offboard-loss action {delays[0]:.2f} s after the last stream message",
          flush=True)
    check(delays[0] <= COM_OF_LOSS_T + 0.5, f"{delays[0]:.2f} s > COM_OF_LOSS_T + 0.5 s")


run(test)
