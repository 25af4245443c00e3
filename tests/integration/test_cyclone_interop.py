"""Another DDS vendor talks to swap (issue #18): a Cyclone DDS 0.10 participant
(tests/interop/cyclone, types from swap's IDL by Cyclone's idlc) joins a small-world mission of
real Fast DDS services, security off. The supervisor runs without --auto-start: the Cyclone probe
starts the mission, reads status, map updates, a map snapshot and semantic meshes, then commands the
return home.
Checked: every decoded sample is sane and carries values the test knows independently (the time
budget given to the supervisor, the mapping resolution, the world's semantic ids);
the supervisor answered both commands as accepted from the Cyclone participant and changed mode;
swapctl (Fast DDS) sees the mode the Cyclone command asked for.

    test_cyclone_interop.py --bin DIR --world W --probe PATH   (or $SWAP_CYCLONE_PROBE)
"""
import argparse
import json
import os
import re
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import check, mission_argv, ProcessGroup, run  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True, help="directory of swap's binaries")
parser.add_argument("--world", required=True)
parser.add_argument("--probe", default=os.environ.get("SWAP_CYCLONE_PROBE"),
                    help="swap_cyclone_probe (default: $SWAP_CYCLONE_PROBE)")
parser.add_argument("--cyclone-config",
                    default=os.path.join(here, "..", "interop", "cyclone", "cyclonedds-localhost.xml"),
                    help="Cyclone DDS configuration (CYCLONEDDS_URI) unless $CYCLONEDDS_URI is set")
parser.add_argument("--duration", type=float, default=600, help="[s] mission time budget given to the supervisor")
parser.add_argument("--timeout", type=float, default=80, help="[s wall] for the probe")
parser.add_argument("--min-map-updates", type=int, default=10, help="map updates to read before the return home")
args = parser.parse_args()
if not args.probe:
    parser.error("--probe or $SWAP_CYCLONE_PROBE is required")


def world_semantics(path):
    """The semantic ids of the world file's objects."""
    return {int(m.group(1)) for m in re.finditer(r"^\s*semantic:\s*(\d+)", open(path).read(), re.M)}


def world_bounds(path):
    """[min, max] of the world file's `bounds: {min: [x, y, z], max: [x, y, z]}`."""
    m = re.search(r"^bounds:\s*\{min:\s*\[([^\]]*)\],\s*max:\s*\[([^\]]*)\]", open(path).read(), re.M)
    return [[float(v) for v in m.group(i).split(",")] for i in (1, 2)]


def test():
    with ProcessGroup("cyclone_interop", env={"SWAP_CLOCK": "sim"}) as group:
        out = group.dir
        argv = mission_argv(args.bin, args.world, out, duration=args.duration)
        argv["supervisor"].remove("--auto-start")  # only the Cyclone participant's command starts it
        t0 = time.monotonic()
        procs = {}
        for n in ["mapping", "meshing", "planner", "supervisor", "sim"]:
            procs[n] = group.start(n, argv[n], exits_by_itself=(n == "sim"))
            group.wait_for_output(procs[n], "ready", timeout=60)
        uri = os.environ.get("CYCLONEDDS_URI") or "file://" + os.path.abspath(args.cyclone_config)
        semantics = world_semantics(args.world)
        # Start; once enough map updates, two map snapshots (the latched one from the mapping's
        # start is empty; the next, 5 s later, has the map) and a mesh of every semantic of the
        # world are in, return home.
        probe = group.start("cyclone", [args.probe, "--domain", group.domain, "--timeout", args.timeout,
                                        "--command", "start", "--command", "home",
                                        "--min-map-updates", args.min_map_updates, "--min-snapshots", 2,
                                        "--min-semantics", len(semantics)],
                            env={"CYCLONEDDS_URI": uri}, exits_by_itself=True)
        t_probe = time.monotonic()
        group.expect_exit(probe, 0, timeout=args.timeout + 20)
        probe_wall = time.monotonic() - t_probe
        events = [json.loads(line) for line in probe.output().splitlines() if line.startswith("{")]
        kinds = lambda k: [e for e in events if e["kind"] == k]
        summary = kinds("summary")[0]
        print(f"cyclone probe: {summary} in {probe_wall:.1f} s")

        # Decoded content, against values the test knows by other means.
        check(summary["insane_samples"] == 0, f"{summary['insane_samples']} samples failed the probe's sanity checks")
        statuses = kinds("status")
        check(statuses[0]["mode"] == "idle", f"the mission was not idle before the Cyclone command: {statuses[0]}")
        for s in statuses:
            ok = s["time_budget"] == args.duration and s["frame_id"] == "world" and 0 <= s["semantic_coverage"] <= 1
            check(ok, f"MissionStatus decoded wrong: {s}")
        resolution = float(re.search(r"^resolution:\s*([\d.]+)", open(
            os.path.join(args.bin, "..", "share", "swap", "mapping.yaml")).read(), re.M).group(1))
        updates = kinds("map_update")
        check(all(u["resolution"] == resolution and u["keys"] == u["log_odds"] for u in updates),
              f"MapUpdate decoded wrong (resolution {resolution}): {updates[:3]}")
        # The probe prints only some updates (the first five may all be empty: the idle robot rescans
        # the same view), so the voxels are checked on its count over all of them.
        check(summary["max_update_keys"] > 0, "no map update with voxels")
        # The full map: an OctoMap stream with the mapping's resolution and the world's bounds
        # (swap_mapping --world).
        bounds = world_bounds(args.world)
        for m in kinds("map_snapshot"):
            check(m["resolution"] == resolution and [m["bounds_min"], m["bounds_max"]] == bounds
                  and m["octree_header"] == "# Octomap OcTree file" and m["octree_bytes"] > 0,
                  f"MapSnapshot decoded wrong (bounds {bounds}): {m}")
        # Samples beyond one UDP datagram travel as DATA_FRAG submessages: at least one such
        # (a map update has 12 bytes per voxel) arrived whole and decoded.
        largest = max(summary["max_snapshot_bytes"], 12 * summary["max_update_keys"])
        check(largest > 65536, f"no sample beyond 64 kB (largest about {largest} bytes): fragmentation untested")
        meshes = [m for m in kinds("mesh") if m["faces"] > 0]
        for m in meshes:
            check(m["semantic_id"] in semantics and m["faces_valid"] and m["total_area"] > 0 and m["points"] > 0,
                  f"SemanticMesh decoded wrong (world semantics {semantics}): {m}")
        check({m["semantic_id"] for m in meshes} == semantics, f"meshes of {semantics} expected: {meshes}")
        print(f"decoded: {len(statuses)} status lines, {summary['map_updates']} map updates "
              f"(resolution {resolution} m, largest {summary['max_update_keys']} voxels), "
              f"{summary['map_snapshots']} snapshots (largest {summary['max_snapshot_bytes']} bytes), "
              f"meshes of semantics {sorted({m['semantic_id'] for m in meshes})} "
              f"(largest {summary['max_mesh_faces']} faces)")

        # The commands: accepted from the Cyclone participant, and carried out.
        replies = [r for r in kinds("reply") if r["accepted"]]
        check([r["command"] for r in replies] == ["start", "home"], f"accepted commands: {replies}")
        for r in replies:
            check(r["issuer"] == "unauthenticated:swap_cyclone_probe",
                  f"issuer {r['issuer']!r}, not the Cyclone participant")
        obeyed = {o["command"]: o["mode"] for o in kinds("obeyed")}
        check(obeyed.get("start") == "exploration" and obeyed.get("home") in ("return_home", "done"),
              f"modes after the commands: {obeyed}")
        supervisor = procs["supervisor"].output()
        check("command start from unauthenticated:swap_cyclone_probe" in supervisor
              and "mode exploration: start command" in supervisor,
              "the supervisor's log does not show the Cyclone participant's start")
        # A Fast DDS participant (swapctl) sees the mode the Cyclone command asked for.
        status = group.start("swapctl-status", [os.path.join(args.bin, "swapctl"), "status", "--timeout", "5"],
                             exits_by_itself=True)
        group.expect_exit(status, 0, timeout=30)
        mode = re.search(r"^mode\s+(\w+)", status.output(), re.M)
        check(mode and mode.group(1) in ("return_home", "done"), f"swapctl status: {status.output()}")
        print(f"commands from Cyclone: start -> {obeyed['start']}, home -> {obeyed['home']}; "
              f"swapctl sees {mode.group(1)}; wall time {time.monotonic() - t0:.1f} s")

run(test)
