"""Every service under a stream of hostile samples on every topic: the valid sample of each type
with random bytes of its CDR overwritten, as far as the real deserialiser accepts it (NaN and huge
numbers, wrong sizes, unknown enum values, garbage strings and ids), from a participant on the
mission's domain for --seconds. Not on the clock and the heartbeats, whose writer is trusted with
everybody's time and liveness (DDS-Security decides who that is). Asserts that no service
crashes or hangs: all run throughout, and afterwards every service still beats and `swapctl
status` answers. What such content does to the mission (a forged path flies the vehicle away, a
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
from swaptest import ProcessGroup, TestFailure, mission_argv, run, start_mission  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--world", required=True)
parser.add_argument("--seconds", type=float, default=20)
parser.add_argument("--seed", type=int, default=1, help="of the mutations (any value: a different stream)")
args = parser.parse_args()
b = lambda name: os.path.join(args.bin, name)
SERVICES = ["swap_mapping", "swap_meshing", "swap_planner", "swap_supervisor", "swap_sim"]


def status(group):
    r = subprocess.run([b("swapctl"), "status", "--timeout", "5"], capture_output=True, text=True, env=group.env,
                       timeout=30)
    return r.returncode, r.stdout + r.stderr


def test():
    with ProcessGroup("hostile_samples", env={"SWAP_CLOCK": "sim"}) as group:
        out = group.dir
        argv = mission_argv(args.bin, args.world, out)
        start_mission(group, argv)
        print(f"hostile samples for {args.seconds:.0f} s, seed {args.seed}", flush=True)
        hostile = group.start("hostile", [b("swap_msg_probe"), "hostile", "--seconds", str(args.seconds),
                                          "--seed", str(args.seed)], exits_by_itself=True)
        group.expect_exit(hostile, 0, timeout=args.seconds + 60)  # check_alive() runs meanwhile
        print("\n".join(l for l in hostile.output().splitlines() if l.startswith("hostile ")))
        # Heartbeats arrive with discovery, after the status at times: ask until every one is in.
        for attempt in range(5):
            time.sleep(2)
            rc, text = status(group)
            missing = [s for s in SERVICES if not re.search(rf"^service {s} ", text, re.M)]
            if rc == 0 and not missing:
                break
        if rc != 0:
            raise TestFailure(f"swapctl status failed after the hostile samples:\n{text}")
        if missing:
            raise TestFailure(f"no heartbeat from {', '.join(missing)} after the hostile samples:\n{text}")
        group.check_alive()
        print("every service survived, beats and answers")


run(test)
