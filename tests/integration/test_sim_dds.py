"""The simulator and a second process exchange clock, clouds and a path command over DDS; the
vehicle arrives at the goal without collision."""
import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import ProcessGroup, run  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--sim", required=True)
parser.add_argument("--driver", required=True)
parser.add_argument("--world", required=True)
args = parser.parse_args()


def test():
    with ProcessGroup("sim_dds") as group:
        sim = group.start("sim", [args.sim, "--world", args.world, "--real-time-factor", "4"])
        group.wait_for_output(sim, "ready", timeout=60)
        driver = group.start("driver", [args.driver, "--goal=-4.5,-1.0,2.0", "--timeout", "60"])
        group.expect_exit(driver, 0, timeout=90)
        print(driver.output().strip().splitlines()[-2])


run(test)
