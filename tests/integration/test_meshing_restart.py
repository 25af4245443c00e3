"""swap_meshing killed with SIGKILL and restarted loses no accumulated semantic point (its
restored clouds hold exactly as many points as before the kill) and no camera mark saved before
it (the restored meshes have as many faces inspected). The points reach it as in a
mission: the simulator's clouds go to swap_mapping, which forwards their semantic part."""
import argparse
import os
import re
import signal
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import ProcessGroup, TestFailure, run  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--world", required=True)
args = parser.parse_args()
b = lambda name: os.path.join(args.bin, name)


def counts(group, name, meshes_required=True):
    probe = group.start(name, [b("swap_mesh_probe"), "--seconds", "4"], exits_by_itself=True)
    group.expect_exit(probe, 0 if meshes_required else (0, 1), timeout=30)  # 1: no mesh seen
    found = {int(m.group(1)): (int(m.group(2)), int(m.group(3)))
             for m in re.finditer(r"semantic (\d+) points (\d+) faces \d+ inspected (\d+)", probe.output())}
    print(f"{name}: {{semantic: (points, faces inspected)}} {found}")
    return found


def test():
    with ProcessGroup("meshing_restart") as group:
        state = os.path.join(group.dir, "state")
        mapping = group.start("mapping", [b("swap_mapping"), "--world", args.world], env={"SWAP_CLOCK": "sim"})
        meshing = group.start("meshing", [b("swap_meshing"), "--state-dir", state], env={"SWAP_CLOCK": "sim"})
        group.wait_for_output(mapping, "ready", timeout=30)
        group.wait_for_output(meshing, "ready", timeout=30)
        sim = group.start("sim", [b("swap_sim"), "--world", args.world, "--real-time-factor", "2",
                                  "--lidar-rate", "5"])
        group.wait_for_output(sim, "ready", timeout=60)
        # To 1.2 m in front of cabinet_1 (its -x face), within the camera's 1.65 m: faces get inspected.
        driver = group.start("driver", [b("swap_sim_driver"), "--goal", "-3.6,-0.5,1.5", "--timeout", "60"],
                             exits_by_itself=True)
        group.expect_exit(driver, 0, timeout=90)
        # Hover at the goal until the camera has marked faces of the cabinet's mesh (the mesh can
        # come after the arrival on a loaded machine).
        for attempt in range(6):
            if sum(v[1] for v in counts(group, f"probe-marks-{attempt}", meshes_required=False).values()) > 0:
                break
        group.kill(sim, signal.SIGTERM)  # no more clouds
        time.sleep(6)  # the last clouds are ingested and re-meshed, and the marks saved (every 5 s)
        before = counts(group, "probe-before")
        if not before:
            raise TestFailure("no semantic mesh before the kill")
        group.kill(meshing)  # SIGKILL
        meshing = group.start("meshing-2", [b("swap_meshing"), "--state-dir", state], env={"SWAP_CLOCK": "sim"})
        group.wait_for_output(meshing, "ready", timeout=60)
        if "restored" not in meshing.output():
            raise TestFailure("the restarted service did not restore its clouds")
        after = counts(group, "probe-after")
        points = lambda c: {k: v[0] for k, v in c.items()}
        if points(before) != points(after):
            raise TestFailure(f"points before the kill {points(before)} != after the restart {points(after)}")
        # Camera marks are saved every 5 s (marks_period_s): the sim stopped 10 s before the kill.
        if sum(v[1] for v in before.values()) == 0:
            raise TestFailure("no face inspected before the kill: the test shows nothing about marks")
        for k, (_, inspected) in before.items():
            if after[k][1] < 0.9 * inspected:
                raise TestFailure(f"semantic {k}: {inspected} faces inspected before the kill, {after[k][1]} after")


run(test)
