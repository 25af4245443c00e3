"""Every message type, with non-trivial content (a 65,536-point cloud among them), published by
one process and checked field by field in another."""
import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import ProcessGroup, TestFailure, run  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--probe", required=True)
parser.add_argument("--config", required=True)
args = parser.parse_args()


def test():
    with ProcessGroup("dds_roundtrip") as group:
        checker = group.start("checker", [args.probe, "check", "--config", args.config])
        group.wait_for_output(checker, "ready", timeout=30)
        publisher = group.start("publisher", [args.probe, "publish", "--timeout", "60"],
                                exits_by_itself=True)
        group.expect_exit(checker, 0, timeout=60)
        group.expect_exit(publisher, 0, timeout=30)
        if "all 14 message types arrived intact" not in checker.output():
            group.failed = True
            raise TestFailure("checker did not report every type")


run(test)
