"""A third-party check of swap_vehicle_px4's wire: swap_cyclone_px4_peer (Cyclone DDS 0.10, types
from the bridge's PX4 IDL under px4_msgs::msg::dds_) stands in for PX4's Agent. The bridge must
read its odometry and status under PX4's exact topic and type names, pass its message format
check, and stream to it: OffboardControlMode before DO_SET_MODE, then ARM, then setpoints in NED
towards the path's waypoint. The peer prints its checks; every one must hold.

    test_px4_cyclone.py --bin DIR --peer PATH --world W --idl DIR
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import ProcessGroup, check, run  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--peer", required=True)
parser.add_argument("--world", required=True)
parser.add_argument("--idl", required=True, help="swap's idl/ directory (swap_idl.py, px4/)")
parser.add_argument("--cyclone-config", default=os.path.join(here, "..", "interop", "cyclone", "cyclonedds-localhost.xml"))
args = parser.parse_args()


def format_hashes():
    """PX4's format hash of each topic the bridge checks, computed from the IDL here (what a
    firmware built from the same .msg files answers)."""
    sys.path.insert(0, args.idl)
    import swap_idl  # noqa: E402
    idl = swap_idl.Parser([os.path.join(args.idl, "px4")])
    for name in ["px4_common", "px4_v1_16"]:
        idl.parse_file(os.path.join(args.idl, "px4", f"{name}.idl"))
    structs = {s.scoped.split("::")[-1]: s for s in idl.definitions.values() if isinstance(s, swap_idl.Struct)}
    topics = {"fmu/out/vehicle_odometry": "VehicleOdometry_", "fmu/out/vehicle_status": "VehicleStatus_",
              "fmu/out/vehicle_command_ack": "VehicleCommandAck_", "fmu/in/offboard_control_mode": "OffboardControlMode_",
              "fmu/in/trajectory_setpoint": "TrajectorySetpoint_", "fmu/in/vehicle_command": "VehicleCommand_"}
    return {t: swap_idl.fnv1a32(swap_idl.msg_fields(idl, structs[s])) for t, s in topics.items()}


def test():
    env = {"CYCLONEDDS_URI": os.environ.get("CYCLONEDDS_URI", f"file://{os.path.abspath(args.cyclone_config)}")}
    with ProcessGroup("px4_cyclone", env=env) as group:
        bridge = group.start("bridge", [os.path.join(args.bin, "swap_vehicle_px4"), "--bounds-world", args.world])
        group.wait_for_output(bridge, "ready", timeout=60)
        hashes = [a for t, h in format_hashes().items() for a in ("--hash", f"{t}={h:#010x}")]
        peer = group.start("peer", [args.peer, "--domain", group.env["SWAP_DOMAIN_ID"], "--timeout", "60"] + hashes,
                           exits_by_itself=True)
        group.wait_until(lambda: '"summary"' in peer.output(), 90, "the peer's summary")
        results = [json.loads(line) for line in peer.output().splitlines() if line.startswith('{"check"')]
        for r in results:
            print(f"{'ok  ' if r['ok'] else 'FAIL'} {r['check']}: {r['detail']}", flush=True)
        check(len(results) == 5 and all(r["ok"] for r in results), "the Cyclone PX4 peer's checks failed")
        check("PX4's message formats match" in bridge.output(), "the bridge did not pass the format check")


run(test)
