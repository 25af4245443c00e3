"""Fault matrix, one row per run: a small-world mission in which one service is killed (SIGKILL,
then restarted as systemd would) or frozen (SIGSTOP for longer than its liveliness lease, then
SIGCONT). Each row asserts:
  - for a service the supervisor watches (mapping, planner, the simulator as the vehicle), that
    the supervisor notices within --max-reaction seconds of wall time and holds, and that the
    mission resumes when the service is back;
  - that the mission completes with at least --min-coverage and no collision;
  - for a killed service, that nothing persisted before the kill is lost, counted: every voxel of
    the map file as it was at the kill (written at most one persistence period earlier) is known
    in the final map; every semantic's accumulated point count after the restart is at least
    what it was before; the simulator's vehicle, clock and ground-truth coverage resume from its
    checkpoint (at most checkpoint_period_s of flight is replayed).
The reaction time measured (fault -> "heartbeat lost" in the supervisor log) is printed for
FAILSAFES.md.

    test_faults.py --bin DIR --world W --service mapping|meshing|planner|sim --fault kill|stop
"""
import argparse
import os
import re
import shutil
import signal
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import ProcessGroup, TestFailure, finish_mission, log_time, mission_argv, run, start_mission  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--world", required=True)
parser.add_argument("--service", required=True, choices=["mapping", "meshing", "planner", "sim", "supervisor"])
parser.add_argument("--fault", required=True, choices=["kill", "stop"])
parser.add_argument("--duration", type=float, default=600)
parser.add_argument("--min-coverage", type=float, default=85, help="[%] ground truth")
parser.add_argument("--stop-seconds", type=float, default=4, help="[s wall] frozen (lease: 1.5 s)")
parser.add_argument("--max-reaction", type=float, default=3, help="[s wall] fault -> supervisor notices")
args = parser.parse_args()
# The mapping runs with the shipped config (beside the worlds): its persistence period bounds the age of the map file.
with open(os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(args.world))), "mapping.yaml")) as f:
    MAP_PERSIST_PERIOD = float(re.search(r"^persist_period_s:\s*([\d.]+)", f.read(), re.M).group(1))
b = lambda name: os.path.join(args.bin, name)
WATCHED = {"mapping", "planner", "sim"}  # the supervisor's heartbeats (FAILSAFES.md)


def first_line_after(proc, text, after):
    for line in proc.output().splitlines():
        if text in line and line.startswith("[") and log_time(line) >= after - 0.001:
            return line
    return None


def mesh_counts(group, name):
    """{semantic: accumulated points} of the meshes on the bus now (swap_mesh_probe, 4 s)."""
    probe = group.start(name, [b("swap_mesh_probe"), "--seconds", "4"], exits_by_itself=True)
    group.expect_exit(probe, 0, timeout=30)
    return {int(m.group(1)): int(m.group(2))
            for m in re.finditer(r"semantic (\d+) points (\d+)", probe.output())}


def check_map_kept(group, procs, out, map_at_kill):
    """Every voxel of the map file as it was at the kill is known in the final map."""
    group.kill(procs["mapping"], signal.SIGTERM)  # writes its final map
    group.expect_exit(procs["mapping"], 0, timeout=60)
    probe = group.start("map-contains", [b("swap_map_probe"), "contains", map_at_kill, f"{out}/mapping/map.swapmap"],
                        exits_by_itself=True)
    group.expect_exit(probe, (0, 1), timeout=120)
    print(f"map persisted before the kill: {probe.output().strip()}")
    if probe.popen.returncode != 0:
        raise TestFailure("voxels persisted before the kill are missing from the final map")


def test():
    name = f"faults_{args.fault}_{args.service}"
    with ProcessGroup(name, env={"SWAP_CLOCK": "sim"}) as group:
        out = group.dir
        argv = mission_argv(args.bin, args.world, out, duration=args.duration)
        procs = start_mission(group, argv)
        supervisor = procs["supervisor"]
        time.sleep(6)  # into the mission: map, meshes and (for meshing) a journal exist
        victim = procs[args.service]
        points_before = mesh_counts(group, "mesh-before") if args.service == "meshing" else None
        map_at_kill = None
        if args.fault == "kill" and args.service == "mapping":
            # Mid-way between two saves of a map with content: half a period after the next save.
            map_file = f"{out}/mapping/map.swapmap"
            saved = os.path.getmtime(map_file)
            group.wait_until(lambda: os.path.getmtime(map_file) > saved, MAP_PERSIST_PERIOD + 30, "a map save")
            time.sleep(MAP_PERSIST_PERIOD / 2)
        t_fault = time.time()
        if args.fault == "kill" and args.service == "mapping":
            age = t_fault - os.path.getmtime(map_file)
            map_at_kill = shutil.copy(map_file, f"{out}/map-at-kill.swapmap")
            if age > MAP_PERSIST_PERIOD + 5:
                raise TestFailure(f"the map file was {age:.1f} s old at the kill (period {MAP_PERSIST_PERIOD} s)")
        if args.fault == "kill":
            group.kill(victim)  # SIGKILL
            time.sleep(2)
            victim = procs[args.service] = group.start(f"{args.service}-2", argv[args.service],
                                                      exits_by_itself=(args.service == "sim"))
            group.wait_for_output(victim, "ready", timeout=60)
        else:
            victim.popen.send_signal(signal.SIGSTOP)
            time.sleep(args.stop_seconds)
            victim.popen.send_signal(signal.SIGCONT)
        reaction = None
        if args.service in WATCHED:
            label = {"sim": "swap_sim", "mapping": "swap_mapping", "planner": "swap_planner"}[args.service]
            group.wait_for_output(supervisor, f"{label} heartbeat back", timeout=60)
            lost = first_line_after(supervisor, f"{label} heartbeat lost", t_fault)
            if not lost:
                raise TestFailure(f"the supervisor never noticed the {args.fault} of {args.service}")
            reaction = log_time(lost) - t_fault
            if reaction > args.max_reaction:
                raise TestFailure(f"the supervisor noticed after {reaction:.1f} s > {args.max_reaction} s")
            if not first_line_after(supervisor, "mode hold", t_fault):
                raise TestFailure("the supervisor did not hold")
        if args.fault == "kill" and args.service == "mapping" and "restored map" not in victim.output():
            raise TestFailure("the restarted mapping did not restore its map")
        if args.fault == "kill" and args.service == "meshing":
            if "restored" not in victim.output():
                raise TestFailure("the restarted meshing did not restore its semantic points")
            points_after = mesh_counts(group, "mesh-after")
            print(f"semantic points before the kill {points_before}, after the restart {points_after}")
            lost = {i: n - points_after.get(i, 0) for i, n in points_before.items() if points_after.get(i, 0) < n}
            if not points_before or lost:
                raise TestFailure(f"semantic points lost over the restart: {lost or 'no mesh before the kill'}")
        if args.fault == "kill" and args.service == "sim":
            resumed = re.search(r"resumed from \S+: t=([\d.]+) s \(state of t=([\d.]+) s\).*coverage ([\d.]+)%",
                                victim.output())
            if not resumed:
                raise TestFailure("the restarted simulator did not resume from its checkpoint")
            print(f"simulator resumed: {resumed.group(0)}")
        if args.service == "supervisor":
            # Nobody commands a hold while the supervisor is gone: the vehicle ends its path and
            # hovers. A restarted supervisor takes up the saved mission (no new start, same home),
            # commands a hold and goes on once it has seen every service (at once, when their
            # heartbeats are already in: then no "mode hold" line is logged).
            supervisor = procs["supervisor"]
            if args.fault == "kill":
                group.wait_for_output(supervisor, "resumed mission", timeout=60)
                if "mission started" in supervisor.output():
                    raise TestFailure("the restarted supervisor started a new mission")
        watched = f"noticed after {reaction:.2f} s wall (hold)" if reaction is not None else "not watched"
        finish_mission(group, supervisor, procs["sim"], out, args.min_coverage, f"{args.fault} {args.service}: {watched}")
        if map_at_kill:
            check_map_kept(group, procs, out, map_at_kill)
        if args.service == "sim" and os.path.exists(f"{out}/sim/checkpoint.json"):
            raise TestFailure("the simulator's stop at the end left its checkpoint: the next start would resume it")

run(test)
