"""Every service under a stream of hostile samples on every topic: the valid sample of each type
with random bytes of its CDR overwritten, as far as the real deserialiser accepts it (NaN and huge
numbers, wrong sizes, unknown enum values, garbage strings and ids), from a participant on the
mission's domain for --seconds. Not on the clock and the heartbeats, whose writer is trusted with
everybody's time and liveness (DDS-Security decides who that is). Asserts that no service
crashes or hangs: all run throughout, the supervisor never loses a heartbeat (a handler stuck
for longer than the 1.5 s lease would show), no service's peak memory grows by more than
--max-growth-mb over the stream, and afterwards every service still beats and `swapctl status`
answers. What such content does to the mission (a forged path flies the vehicle away, a
forged command aborts) is a matter of authority, not robustness: under DDS-Security only the
identities of config/security/access.yaml may write those topics (integration.security).

    test_hostile_samples.py --bin DIR --world W
"""

import argparse
import os
import re
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "harness"))
from swaptest import ProcessGroup, TestFailure, log_time, mission_argv, run, start_mission  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--world", required=True)
parser.add_argument("--seconds", type=float, default=20)
parser.add_argument("--seed", type=int, default=1, help="of the mutations (any value: a different stream)")
parser.add_argument("--max-growth-mb", type=float, default=256, help="peak memory growth allowed per service")
args = parser.parse_args()
b = lambda name: os.path.join(args.bin, name)
SERVICES = ["swap_mapping", "swap_meshing", "swap_planner", "swap_supervisor", "swap_sim"]


def status(group):
    r = subprocess.run([b("swapctl"), "status", "--timeout", "5"], capture_output=True, text=True, env=group.env,
                       timeout=30)
    return r.returncode, r.stdout + r.stderr


def peak_mb(proc):
    """The process's peak resident memory so far (VmHWM), in MB."""
    with open(f"/proc/{proc.popen.pid}/status") as f:
        return int(re.search(r"^VmHWM:\s+(\d+) kB", f.read(), re.M).group(1)) / 1024


def test():
    with ProcessGroup("hostile_samples", env={"SWAP_CLOCK": "sim"}) as group:
        out = group.dir
        argv = mission_argv(args.bin, args.world, out)
        procs = start_mission(group, argv)
        before = {name: peak_mb(p) for name, p in procs.items()}
        print(f"hostile samples for {args.seconds:.0f} s, seed {args.seed}", flush=True)
        hostile = group.start("hostile", [b("swap_msg_probe"), "hostile", "--seconds", str(args.seconds),
                                          "--seed", str(args.seed)], exits_by_itself=True)
        group.expect_exit(hostile, 0, timeout=args.seconds + 60)  # check_alive() runs meanwhile
        print("\n".join(l for l in hostile.output().splitlines() if l.startswith("hostile ")))
        after = {name: peak_mb(p) for name, p in procs.items()}
        print("peak memory MB before -> after: " + ", ".join(f"{n} {before[n]:.0f} -> {after[n]:.0f}" for n in procs))
        grown = [n for n in procs if after[n] - before[n] > args.max_growth_mb]
        if grown:
            raise TestFailure(f"peak memory grew by more than {args.max_growth_mb} MB in {', '.join(grown)}")
        # A handler stuck past the lease shows as a lost heartbeat; one back within a second or so
        # of the 2 s timeout is the loaded machine, longer is a hang.
        log = procs["supervisor"].output().splitlines()
        for i, line in enumerate(log):
            m = re.match(r"\[.*?(\S+) heartbeat lost", line)
            if not m:
                continue
            back = next((l for l in log[i:] if f"{m.group(1)} heartbeat back" in l), None)
            gap = log_time(back) - log_time(line) if back else None
            print(f"under the hostile samples: {line.strip()} (back after {gap:.1f} s)" if gap is not None else line)
            if gap is None or gap > 3:
                raise TestFailure(f"{m.group(1)} stopped beating under the hostile samples")
        print(f"heartbeats: {sum('heartbeat lost' in l for l in log)} lost and back within 3 s")
        # Heartbeats arrive with discovery, after the status at times: ask until every one is in.
        # (A hostile plan request ends within its pledge: the planner's deadline is the request's
        # budget, capped at the config's max_time_budget_s, so the planner keeps beating while it plans.)
        for attempt in range(10):
            time.sleep(2)
            rc, text = status(group)
            missing = [s for s in SERVICES if not re.search(rf"^service {s} ", text, re.M)]
            if rc == 0 and not missing:
                break
            print(f"status {attempt + 1}: exit {rc}, no heartbeat from {', '.join(missing) or '-'}", flush=True)
        if rc != 0:
            raise TestFailure(f"swapctl status failed after the hostile samples:\n{text}")
        if missing:
            raise TestFailure(f"no heartbeat from {', '.join(missing)} after the hostile samples:\n{text}")
        group.check_alive()
        print("every service survived, beats and answers")


run(test)
