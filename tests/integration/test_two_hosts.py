"""A robot and a ground station on two hosts: two Linux network namespaces joined by a veth pair,
each with an address this test assigns, unicast discovery only (SWAP_DDS_PEERS, the swap_robot and
swap_ground profiles). The robot runs the simulator, mapping, planner and supervisor; the ground
station runs meshing and swapctl. Mid-mission the link goes down for --outage seconds: onboard
mapping, planning and supervision keep running (the mission clock and the flown distance advance
and the mission does not hold: meshing is not needed to fly), and once the link is back meshing
catches up and the mission completes. Every semantic point that mapping published reaches meshing (counted at both ends).

Needs root (ip netns, veth)."""
import argparse
import json
import os
import re
import signal
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import ProcessGroup, TestFailure, run  # noqa: E402
from twohosts import TwoHosts  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--world", required=True)
parser.add_argument("--duration", type=float, default=600)
parser.add_argument("--min-coverage", type=float, default=90, help="[%] ground truth")
parser.add_argument("--outage", type=float, default=15, help="[s wall] link down")
parser.add_argument("--real-time-factor", type=float, default=4, help="so that the outage falls mid-mission")
parser.add_argument("--lidar-rate", type=float, default=2, help="[Hz] (the config's 10 Hz for a bandwidth figure)")
args = parser.parse_args()
b = lambda name: os.path.join(args.bin, name)
hosts = TwoHosts("swaph", net=213)
robot, ground = hosts.robot, hosts.ground


def mission_time(group):
    """(mission time, summary line, swapctl output, distance flown), read by swapctl on the robot."""
    p = group.start(f"status-{time.monotonic():.0f}", robot([b("swapctl"), "status", "--timeout", "5"]),
                    exits_by_itself=True)
    group.expect_exit(p, 0, timeout=30)
    out = p.output()
    t = re.search(r"^time\s+([\d.]+) /", out, re.M)
    mode = re.search(r"^mode\s+(.*)$", out, re.M)
    flown = re.search(r"flown (\d+) m", out)
    if not t or not mode or not flown:
        raise TestFailure(f"unexpected swapctl status output:\n{out}")
    return float(t.group(1)), f"mission time {t.group(1)} s, {mode.group(1)}, flown {flown.group(1)} m", out, \
        float(flown.group(1))


def count(proc, pattern):
    m = re.search(pattern, proc.output())
    if not m:
        raise TestFailure(f"{proc.name} printed no '{pattern}'")
    return int(m.group(1)), int(m.group(2))


def test():
    with hosts, ProcessGroup("two_hosts", env={"SWAP_CLOCK": "sim"}) as group:
        out = group.dir
        meshing = group.start("meshing", ground([b("swap_meshing"), "--state-dir", f"{out}/meshing"]))
        procs = {
            "mapping": group.start("mapping", robot([b("swap_mapping"), "--world", args.world,
                                                     "--state-dir", f"{out}/mapping"])),
            "planner": group.start("planner", robot([b("swap_planner")])),
            "supervisor": group.start("supervisor", robot([b("swap_supervisor"), "--auto-start",
                                                           "--duration", str(args.duration)])),
        }
        for p in list(procs.values()) + [meshing]:
            group.wait_for_output(p, "ready", timeout=60)
        sim = group.start("sim", robot([b("swap_sim"), "--world", args.world, "--duration",
                                        str(args.duration + 60), "--out", f"{out}/sim",
                                        "--real-time-factor", str(args.real_time_factor), "--lidar-rate",
                                        str(args.lidar_rate)]),
                    exits_by_itself=True)
        group.wait_for_output(sim, "ready", timeout=60)
        supervisor = procs["supervisor"]
        group.wait_for_output(supervisor, "mission started", timeout=60)
        # The ground station sees the mission (discovery across the link, unicast only).
        status = group.start("ground-status", ground([b("swapctl"), "status", "--timeout", "10"]),
                             exits_by_itself=True)
        group.expect_exit(status, 0, timeout=30)
        time.sleep(4)  # into exploration, with meshes on the ground
        before = mission_time(group)
        supervisor_log_at_cut = supervisor.output()
        hosts.link(False)
        print(f"link down at {before[1]}", flush=True)
        t_down = time.monotonic()
        while time.monotonic() - t_down < args.outage:
            group.check_alive()
            time.sleep(0.2)
        during = mission_time(group)
        cut = group.start("ground-status-cut", ground([b("swapctl"), "status", "--timeout", "3"]),
                          exits_by_itself=True)
        group.expect_exit(cut, 1, timeout=30)  # nothing of the robot reaches the ground
        hosts.link(True)
        print(f"link up after {args.outage:.0f} s at {during[1]}", flush=True)
        if "swap_meshing" in during[2]:
            raise TestFailure("the robot still heard the ground station's meshing with the link down")
        if during[0] <= before[0] or during[3] <= before[3]:
            raise TestFailure(f"the onboard mission stopped while the link was down ({before[1]} -> {during[1]})")
        if "heartbeat lost" in supervisor.output()[len(supervisor_log_at_cut):]:
            raise TestFailure("a failsafe fired while the link was down (meshing is not needed to fly)")
        group.wait_for_output(supervisor, "mission done", timeout=900)
        group.kill(sim, signal.SIGTERM)
        # Wait until meshing has every semantic point mapping sent (both report it in their
        # heartbeat status) before stopping them: no fixed sleep.
        deadline = time.monotonic() + 60
        while True:
            status = mission_time(group)[2]
            sent_now = re.search(r"(\d+) semantic points sent", status)
            got_now = re.search(r"(\d+) semantic points received", status)
            if sent_now and got_now and sent_now.group(1) == got_now.group(1):
                break
            if time.monotonic() > deadline:
                raise TestFailure(f"meshing did not catch up within 60 s:\n{status}")
            time.sleep(1)
        group.kill(procs["mapping"], signal.SIGTERM)
        group.kill(meshing, signal.SIGTERM)
        sent = count(procs["mapping"], r"published (\d+) semantic points in (\d+) samples")
        clouds = count(procs["mapping"], r"of (\d+) points in (\d+) accepted clouds")
        got = count(meshing, r"received (\d+) semantic points in (\d+) samples")
        summary = json.load(open(f"{out}/sim/summary.json"))
        print(f"coverage {summary['coverage_percent']:.1f} %, collisions {summary['collisions']}; semantic "
              f"points sent {sent[0]} in {sent[1]} samples, received {got[0]} in {got[1]}")
        print(supervisor.output().split("mission done")[1].splitlines()[0])
        # On the wire a point is 12 B of xyz + 2 B of semantic id + 1 B of flags.
        per_scan = 15 * sent[0] / max(1, clouds[1])
        rate = args.lidar_rate
        print(f"link at a {rate:g} Hz lidar: {per_scan / 1e3:.1f} kB of semantic points per scan "
              f"({100 * sent[0] / max(1, clouds[0]):.1f} % of the cloud's points), {rate * per_scan / 1e6:.2f} MB "
              f"per mission second instead of {rate * 15 * clouds[0] / max(1, clouds[1]) / 1e6:.2f} MB for the full clouds")
        if sent[0] == 0 or sent != got:
            raise TestFailure(f"semantic points published {sent} != received by meshing {got}")
        if summary["collisions"] != 0:
            raise TestFailure(f"{summary['collisions']} collisions")
        if summary["coverage_percent"] < args.min_coverage:
            raise TestFailure(f"coverage {summary['coverage_percent']:.1f} % < {args.min_coverage} %")




run(test)
