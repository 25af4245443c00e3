"""swap_meshing killed with SIGKILL and restarted loses no accumulated semantic point: its
restored clouds hold exactly as many points as before the kill. The points reach it as in a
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


def counts(group, name):
    probe = group.start(name, [b("swap_mesh_probe"), "--seconds", "4"], exits_by_itself=True)
    group.expect_exit(probe, 0, timeout=30)
    found = {int(m.group(1)): int(m.group(2)) for m in re.finditer(r"semantic (\d+) points (\d+)", probe.output())}
    print(f"{name}: {found}")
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
        driver = group.start("driver", [b("swap_sim_driver"), "--goal", "-4.5,2.5,2.0", "--timeout", "60"],
                             exits_by_itself=True)
        group.expect_exit(driver, 0, timeout=90)
        group.kill(sim, signal.SIGTERM)  # no more clouds
        time.sleep(3)  # the last clouds are ingested and re-meshed
        before = counts(group, "probe-before")
        if not before:
            raise TestFailure("no semantic mesh before the kill")
        group.kill(meshing)  # SIGKILL
        meshing = group.start("meshing-2", [b("swap_meshing"), "--state-dir", state], env={"SWAP_CLOCK": "sim"})
        group.wait_for_output(meshing, "ready", timeout=60)
        if "restored" not in meshing.output():
            raise TestFailure("the restarted service did not restore its clouds")
        after = counts(group, "probe-after")
        if before != after:
            raise TestFailure(f"points before the kill {before} != after the restart {after}")


run(test)
