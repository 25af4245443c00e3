"""A third-party driver feeds swap: a Cyclone DDS program (swap_cyclone_cloud_feeder, not swap's
code) publishes a recorded, segmented scan on swap/sensor/cloud as INTEROP.md "Feeding swap your
own sensor" specifies, and a real swap_mapping maps it: every scan and every point accepted, its
labelled points forwarded as semantic points (swap/semantic/points) scan by scan."""
import argparse
import os
import re
import signal
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import ProcessGroup, TestFailure, run  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True, help="directory of swap's binaries")
parser.add_argument("--world", required=True, help="its bounds are the map's")
parser.add_argument("--feeder", required=True)
parser.add_argument("--cyclone-config", default=os.path.join(here, "..", "interop", "cyclone", "cyclonedds-localhost.xml"))
args = parser.parse_args()

SCANS = 5


def write_scan(path):
    """A wall 4 m in front of the sensor, 4 m wide and 2.5 m high, every 5 cm; its right half is
    semantic 3 (a structure of interest), the rest unlabelled. Returns (points, labelled)."""
    n = labelled = 0
    with open(path, "w") as f:
        f.write("# x y z label, world frame\n")
        for i in range(81):
            for j in range(51):
                y, z = -2.0 + 0.05 * i, 0.5 + 0.05 * j
                label = 3 if y > 0 else 0
                f.write(f"5.0 {y:.2f} {z:.2f} {label}\n")
                n += 1
                labelled += label != 0
    return n, labelled


def test():
    uri = os.environ.get("CYCLONEDDS_URI") or "file://" + os.path.abspath(args.cyclone_config)
    with ProcessGroup("cloud_feeder", env={"CYCLONEDDS_URI": uri}) as group:
        scan = os.path.join(group.dir, "scan.xyz")
        points, labelled = write_scan(scan)
        mapping = group.start("mapping", [os.path.join(args.bin, "swap_mapping"), "--world", args.world])
        group.wait_for_output(mapping, "ready", timeout=60)
        feeder = group.start("feeder", [args.feeder, "--file", scan, "--scans", str(SCANS), "--rate", "2",
                                        "--sensor", "1,0,1.5"], exits_by_itself=True)
        group.expect_exit(feeder, 0, timeout=60)
        group.kill(mapping, signal.SIGTERM)
        text = mapping.output()
        m = re.search(r"published (\d+) semantic points in (\d+) samples, of (\d+) points in (\d+) accepted clouds", text)
        if not m:
            raise TestFailure(f"swap_mapping did not report what it took:\n{text[-2000:]}")
        semantic, samples, taken, clouds = map(int, m.groups())
        print(f"feeder: {SCANS} scans of {points} points ({labelled} labelled); mapping: {clouds} clouds "
              f"accepted, {taken} points, {semantic} semantic points forwarded in {samples} samples")
        if clouds != SCANS or taken != SCANS * points:
            raise TestFailure(f"mapping accepted {clouds} clouds / {taken} points of {SCANS} x {points}")
        if semantic != SCANS * labelled or samples != SCANS:
            raise TestFailure(f"mapping forwarded {semantic} semantic points in {samples} samples, "
                              f"expected {SCANS * labelled} in {SCANS}")
        print(f"mapping log: {m.group(0)}")


run(test)
