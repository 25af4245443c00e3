"""Fault matrix, one row per run: a small-world mission in which one service is killed (SIGKILL,
then restarted as systemd would) or frozen (SIGSTOP for longer than its liveliness lease, then
SIGCONT). Each row asserts:
  - for a service the supervisor watches (mapping, planner, the simulator as the vehicle), that
    the supervisor notices within --max-reaction seconds of wall time and holds, and that the
    mission resumes when the service is back;
  - that the mission completes with at least --min-coverage and no collision;
  - for a killed mapping or meshing, that its persisted state comes back (map restored, semantic
    points restored).
The reaction time measured (fault -> "heartbeat lost" in the supervisor log) is printed for
FAILSAFES.md.

    test_faults.py --bin DIR --world W --service mapping|meshing|planner|sim --fault kill|stop
"""
import argparse
import os
import re
import signal
import sys
import time
from datetime import datetime

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import ProcessGroup, TestFailure, finish_mission, mission_argv, run, start_mission  # noqa: E402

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
WATCHED = {"mapping", "planner", "sim"}  # the supervisor's heartbeats (FAILSAFES.md)


def log_time(line):
    """Wall time of a log line '[HH:MM:SS.mmm] ...' today, in seconds since the epoch."""
    stamp = re.match(r"\[(\d\d:\d\d:\d\d\.\d\d\d)\]", line).group(1)
    day = datetime.now().strftime("%Y-%m-%d")
    return datetime.strptime(f"{day} {stamp}", "%Y-%m-%d %H:%M:%S.%f").timestamp()


def first_line_after(proc, text, after):
    for line in proc.output().splitlines():
        if text in line and line.startswith("[") and log_time(line) >= after - 0.001:
            return line
    return None


def test():
    name = f"faults_{args.fault}_{args.service}"
    with ProcessGroup(name, env={"SWAP_CLOCK": "sim"}) as group:
        out = group.dir
        argv = mission_argv(args.bin, args.world, out, duration=args.duration)
        procs = start_mission(group, argv)
        supervisor = procs["supervisor"]
        time.sleep(6)  # into the mission: map, meshes and (for meshing) a journal exist
        victim = procs[args.service]
        t_fault = time.time()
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
        if args.fault == "kill" and args.service == "meshing" and "restored" not in victim.output():
            raise TestFailure("the restarted meshing did not restore its semantic points")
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

run(test)
