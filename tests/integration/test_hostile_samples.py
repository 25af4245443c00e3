"""Every service of a live small-world mission under a stream of hostile samples on every topic:
swap_hostile_peer sends, as raw bytes under each swap type's name, truncated payloads, wrong
encapsulations, booleans and enums out of range, lengths beyond the payload, NaN/Inf/huge
values in floats and doubles, and the crafted well-formed samples that once froze or exhausted a
receiver, for --seconds. Asserts that
  - no service dies or restarts, and no heartbeat is lost for more than 3 s;
  - no service's peak memory grows by more than --max-growth-mb over the stream;
  - the refusals show per topic and sender in `swapctl status`;
  - the mission still completes with at least --min-coverage and no collision.
With --secure every process runs under DDS-Security and two hostile peers hold real, authorised
identities, each sending to what its permissions let it write: an operator (mallory) to the
mission commands, and the ground station's own identity (ground, a compromised ground
station) to the heartbeats, which every service that watches health reads; among them well-formed
beats in swap_planner's name saying it stops, which the supervisor must reject by their origin.

    test_hostile_samples.py --bin DIR --world W [--seconds S] [--seed N] [--secure --pki-tool T]
"""

import argparse
import os
import re
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "harness"))
from swaptest import (ProcessGroup, TestFailure, check, finish_mission, log_time, mission_argv, run,  # noqa: E402
                      start_mission)

parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--world", required=True)
parser.add_argument("--seconds", type=float, default=20)
parser.add_argument("--seed", type=int, default=1, help="of the mutations (any value: a different stream)")
parser.add_argument("--max-growth-mb", type=float, default=256, help="peak memory growth allowed per service")
parser.add_argument("--min-coverage", type=float, default=85, help="[%] ground truth at the mission's end")
parser.add_argument("--secure", action="store_true", help="DDS-Security on; the peers as an operator and a ground identity")
parser.add_argument("--pki-tool", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                                       "tools", "pki", "swap_pki.py"))
args = parser.parse_args()
b = lambda name: os.path.join(args.bin, name)
SERVICES = ["swap_mapping", "swap_meshing", "swap_planner", "swap_supervisor", "swap_sim"]
# Topics every peer can write with security off, and what the receivers must show refused.
EXPECTED_REFUSALS = ["swap/sim/clock", "swap/map/update", "swap/planner/result", "swap/vehicle/command",
                     "swap/health", "swap/mission/command"]
# Under DDS-Security: the peers' identities and what their permissions let them write.
PEERS_SECURE = {"mallory": ("operator", ["swap/mission/command"]),
                "ground": ("ground", ["swap/health"])}


def make_pki(directory):
    table = os.path.join(os.path.dirname(os.path.abspath(args.pki_tool)), "..", "..", "config", "security",
                         "access.yaml")
    steps = [["init", directory, "--table", table]]
    steps += [["issue", n, "--role", "robot", "--dir", directory] for n in ["sim", "mapping", "planner", "supervisor"]]
    steps += [["issue", "meshing", "--role", "ground", "--dir", directory],
              ["issue", "operator", "--role", "operator", "--dir", directory]]
    steps += [["issue", name, "--role", role, "--dir", directory] for name, (role, _) in PEERS_SECURE.items()]
    for step in steps:
        r = subprocess.run([sys.executable, args.pki_tool] + step, capture_output=True, text=True)
        check(r.returncode == 0, f"swap_pki.py {' '.join(step)}: {r.stderr.strip()}")


def status(group):
    r = subprocess.run([b("swapctl"), "status", "--timeout", "5"], capture_output=True, text=True, env=group.env,
                       timeout=30)
    return r.returncode, r.stdout + r.stderr


def peak_mb(proc):
    """The process's peak resident memory so far (VmHWM), in MB."""
    with open(f"/proc/{proc.popen.pid}/status") as f:
        return int(re.search(r"^VmHWM:\s+(\d+) kB", f.read(), re.M).group(1)) / 1024


def heartbeat_gaps(supervisor):
    """Lost heartbeats in the supervisor's log and how long each stayed lost [s] (None: never back)."""
    log = supervisor.output().splitlines()
    gaps = []
    for i, line in enumerate(log):
        m = re.match(r"\[.*?(\S+) heartbeat lost", line)
        if not m:
            continue
        back = next((l for l in log[i:] if f"{m.group(1)} heartbeat back" in l), None)
        gaps.append((m.group(1), log_time(back) - log_time(line) if back else None))
    return gaps


def test():
    name = "hostile_samples" + ("_secure" if args.secure else "")
    with ProcessGroup(name, env={"SWAP_CLOCK": "sim"}) as group:
        out = group.dir
        if args.secure:
            make_pki(f"{out}/pki")
            group.env.update({"SWAP_SECURITY": "on", "SWAP_PKI_DIR": f"{out}/pki"})
            group.env.pop("SWAP_IDENTITY", None)
        procs = start_mission(group, mission_argv(args.bin, args.world, out))
        before = {n: peak_mb(p) for n, p in procs.items()}
        peers = PEERS_SECURE if args.secure else {None: (None, None)}
        print(f"hostile samples for {args.seconds:.0f} s, seed {args.seed}, from "
              + ", ".join(f"{n} ({r})" for n, (r, _) in peers.items() if n) if args.secure else
              f"hostile samples for {args.seconds:.0f} s, seed {args.seed}", flush=True)
        hostile = []
        for identity, (role, topics) in peers.items():
            argv = [b("swap_hostile_peer"), "--seconds", str(args.seconds), "--seed", str(args.seed)]
            if topics:
                argv += ["--topics", ",".join(topics)]
            if identity == "ground":
                argv += ["--impersonate", "swap_planner"]  # a ground certificate claiming to be the planner
            hostile.append(group.start(f"hostile-{identity or 'peer'}", argv, exits_by_itself=True,
                                       env={"SWAP_IDENTITY": identity} if identity else None))
        for h in hostile:
            group.expect_exit(h, 0, timeout=args.seconds + 60)  # check_alive() runs meanwhile
            print("\n".join(l for l in h.output().splitlines() if l.startswith("hostile ")))
        after = {n: peak_mb(p) for n, p in procs.items()}
        print("peak memory MB before -> after: " + ", ".join(f"{n} {before[n]:.0f} -> {after[n]:.0f}" for n in procs))
        grown = [n for n in procs if after[n] - before[n] > args.max_growth_mb]
        check(not grown, f"peak memory grew by more than {args.max_growth_mb} MB in {', '.join(grown)}")
        gaps = heartbeat_gaps(procs["supervisor"])
        for service, gap in gaps:
            print(f"under the hostile samples: {service} heartbeat lost, back after {gap:.1f} s" if gap is not None
                  else f"under the hostile samples: {service} heartbeat lost and never back")
            check(gap is not None and gap <= 3, f"{service} stopped beating under the hostile samples")

        # The refusals, per topic and sender, in swapctl status (heartbeats arrive with discovery).
        expected = sorted({t for _, (_, topics) in peers.items() for t in (topics or EXPECTED_REFUSALS)})
        for attempt in range(10):
            rc, text = status(group)
            missing = [s for s in SERVICES if not re.search(rf"^service {s} ", text, re.M)]
            unshown = [t for t in expected if not re.search(rf"refused \d+ +on {re.escape(t)} +from "
                                                             rf"\S*(swap_hostile_peer|mallory|CN=ground)", text)]
            if rc == 0 and not missing and not unshown:
                break
            time.sleep(2)
        print("\n".join(l for l in text.splitlines() if "refused" in l))
        check(rc == 0, f"swapctl status failed after the hostile samples:\n{text}")
        check(not missing, f"no heartbeat from {', '.join(missing)} after the hostile samples:\n{text}")
        check(not unshown, f"swapctl status shows no refusals on {', '.join(unshown)}:\n{text}")
        if args.secure:
            # The ground identity's beats in swap_planner's name: rejected by origin, never believed.
            log = procs["supervisor"].output()
            forged = [l for l in log.splitlines() if "its service is not its sender" in l]
            print(f"impersonation: {forged[0].split('] ')[-1] if forged else 'no rejection logged'}", flush=True)
            check(any("swap_planner from CN=ground,OU=ground,O=swap" in l for l in forged),
                  "the supervisor did not reject the ground identity's heartbeats in swap_planner's name")
            check("swap_planner says it is stopping" not in log,
                  "the supervisor believed a forged 'stopping' from the ground identity")
        group.check_alive()
        finish_mission(group, procs["supervisor"], procs["sim"], out, args.min_coverage,
                       "after the hostile samples")


run(test)
