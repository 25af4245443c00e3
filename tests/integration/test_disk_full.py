"""Disk-full row of the fault matrix: the state directories of mapping, meshing and the supervisor
live on a small tmpfs that a filler file fills mid-mission. Asserts that
  - every service keeps running and reports the failed save (its log, DEGRADED in `swapctl
    status`);
  - the state saved before stays intact and loads: a mapping killed and restarted while the disk
    is still full restores its map, and the supervisor's mission.json still parses;
  - once space returns the services save again, and the mission completes with at least
    --min-coverage and no collision.

    test_disk_full.py --bin DIR --world W
"""

import argparse
import errno
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "harness"))
from swaptest import ProcessGroup, TestFailure, finish_mission, mission_argv, run, start_mission  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--world", required=True)
parser.add_argument("--duration", type=float, default=600)
parser.add_argument("--min-coverage", type=float, default=85, help="[%] ground truth")
parser.add_argument("--tmpfs-mb", type=int, default=64)
args = parser.parse_args()
b = lambda name: os.path.join(args.bin, name)


def fill(path):
    """Writes `path` until the file system is full; returns the bytes written."""
    chunk = b"\0" * (1 << 20)
    written = 0
    with open(path, "wb", buffering=0) as f:
        while True:
            try:
                written += f.write(chunk)
            except OSError as e:
                if e.errno != errno.ENOSPC:
                    raise
                return written


def test():
    # Mounted around the process group, so that the services have stopped before it goes.
    state = tempfile.mkdtemp(prefix="swap-disk-full-state-")
    subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={args.tmpfs_mb}m", "swap-disk-full", state], check=True)
    try:
        with ProcessGroup("disk_full", env={"SWAP_CLOCK": "sim"}) as group:
            print(f"state directories on a {args.tmpfs_mb} MiB tmpfs at {state}", flush=True)
            run_mission(group, group.dir, state)
    finally:
        subprocess.run(["umount", "-l", state])
        os.rmdir(state)


def run_mission(group, out, state):
    argv = mission_argv(args.bin, args.world, out, state=state, duration=args.duration)
    procs = start_mission(group, argv)
    supervisor = procs["supervisor"]
    time.sleep(12)  # every service has saved its state at least once (mapping: every 10 s)
    for path in [f"{state}/mapping/map.swapmap", f"{state}/supervisor/mission.json"]:
        if not os.path.exists(path):
            raise TestFailure(f"{path} not written before the disk filled")

    filled = fill(f"{state}/filler")
    print(f"disk full: filler of {filled >> 20} MiB", flush=True)
    group.wait_for_output(supervisor, "cannot save the mission state", timeout=10)
    group.wait_for_output(procs["mapping"], "cannot persist the map", timeout=20)
    group.wait_for_output(procs["meshing"], "points meshed but not journaled", timeout=30)
    # A new swapctl hears each heartbeat once discovery is through, after its status at times:
    # ask until every service is in.
    for attempt in range(5):
        status = subprocess.run([b("swapctl"), "status", "--timeout", "5"], capture_output=True, text=True,
                                env=group.env, timeout=30).stdout
        rows = {s: [l for l in status.splitlines() if l.startswith(f"service {s} ")]
                for s in ["swap_mapping", "swap_meshing", "swap_supervisor"]}
        if all(rows.values()):
            break
    for service, lines in rows.items():
        if not any("DEGRADED" in line for line in lines):
            raise TestFailure(f"{service} not reported DEGRADED while the disk is full:\n{status}")
    # The state saved before the disk filled is intact: it parses, and a restarted mapping loads it.
    with open(f"{state}/supervisor/mission.json") as f:
        if json.load(f)["format"] != "swap-supervisor-checkpoint":
            raise TestFailure("mission.json damaged by the full disk")
    group.kill(procs["mapping"])
    time.sleep(1)
    procs["mapping"] = group.start("mapping-2", argv["mapping"])
    group.wait_for_output(procs["mapping"], "restored map", timeout=60)
    group.wait_for_output(procs["mapping"], "ready", timeout=60)
    group.wait_for_output(procs["mapping"], "cannot persist the map", timeout=30)

    os.unlink(f"{state}/filler")
    print("space back", flush=True)
    group.wait_for_output(supervisor, "mission state saved again", timeout=20)
    group.wait_for_output(procs["mapping"], "map persisted again", timeout=30)
    finish_mission(group, supervisor, procs["sim"], out, args.min_coverage, "disk full")

run(test)
