"""A small-world mission recorded with `swapctl record` (MCAP) replays with `swapctl play` into the
ground tools with the live run's final figures: `swapctl status` and swap_ground's /api/state
show the mode, coverage, explored volume, distance and semantic phases that the live run's own
report (mission.json, written by `swapctl export` at its end) holds.

Third-party readers: @mcap/core's indexed reader (Foxglove's) reads the file, and every message
of every channel decodes with @foxglove/omgidl-serialization from the schema in the file; its
counts equal `swapctl info`'s and the recorder's, its last status the live report's, and the
3D scene's channels (/scene/*, /tf) are in the file.

A recording cut off mid-write plays up to its last whole chunk and says so; a corrupt chunk stops
play with exit 2 after what came before it (nothing twice); a file that is not MCAP is refused.
`swap_ground --replay FILE.mcap` serves the page from the recording alone, with the live figures.

    test_record_play.py --bin DIR --world W --node-modules DIR
"""
import argparse
import json
import os
import re
import signal
import subprocess
import sys
import urllib.request

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import check, ProcessGroup, run  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")

parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--world", required=True)
parser.add_argument("--node-modules", required=True, help="tests/interop/foxglove's packages (tools/swap deps)")
args = parser.parse_args()
MODES = re.search(r"enum MissionMode \{([^}]*)\}", open(os.path.join(ROOT, "idl", "mission.idl")).read()).group(1)
MODES = [m.strip()[len("MODE_"):].lower() for m in MODES.split(",") if m.strip()]
PHASES = re.search(r"enum SemanticPhase \{([^}]*)\}", open(os.path.join(ROOT, "idl", "mission.idl")).read()).group(1)
PHASES = [m.strip()[len("SEMANTIC_"):].lower() for m in PHASES.split(",") if m.strip()]


def swapctl(group, *argv, timeout=30):
    return subprocess.run([os.path.join(args.bin, "swapctl"), *argv], env=group.env, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=timeout)


def status_figures(text):
    """What `swapctl status` prints: mode, mesh coverage %, explored m3, flown m, {semantic: (phase, %)}."""
    mode = re.search(r"^mode\s+(\S+)", text, re.M).group(1)
    coverage = float(re.search(r"^coverage\s+([\d.]+) %", text, re.M).group(1))
    explored, flown = (float(v) for v in re.search(r"^explored\s+([\d.]+) m3, flown ([\d.]+) m", text, re.M).groups())
    semantics = {int(i): (phase, float(c)) for i, phase, c in
                 re.findall(r"^semantic (\d+)\s+(\S+)\s+([\d.]+) %", text, re.M)}
    return mode, coverage, explored, flown, semantics


def test():
    with ProcessGroup("record_play") as group:
        recording = os.path.join(group.dir, "mission.mcap")
        out = os.path.join(group.dir, "live")
        # Raw lidar clouds (1 MB per scan) and the semantic points are left out: the ground tools do
        # not read them.
        recorder = group.start("recorder", [os.path.join(args.bin, "swapctl"), "record", recording, "--exclude",
                                            "swap/sensor/cloud,swap/semantic/points"], exits_by_itself=True)
        group.wait_for_output(recorder, "swapctl record: 13 topics", timeout=30)
        demo = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "demo.py"), "--world", args.world,
                               "--duration", "600", "--bin", args.bin, "--out", out, "--quiet"],
                              env=group.env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=400)
        print(demo.stdout[-1500:])
        check(demo.returncode == 0, f"the live mission's demo exited with {demo.returncode}")
        recorder.popen.send_signal(signal.SIGINT)
        group.expect_exit(recorder, 0, timeout=30)
        check(os.path.exists(os.path.join(out, "mission.json")), "the live mission's export wrote no mission.json")
        live = json.load(open(os.path.join(out, "mission.json")))
        recorded = int(re.search(r"swapctl record: (\d+) samples", recorder.output()).group(1))
        print(f"recorded {recorded} samples in {os.path.getsize(recording) / 1e6:.1f} MB; live: mode {live['mode']}, "
              f"coverage {100 * live['mesh_coverage']:.1f} %")
        third_party_reads(recording, recorded, live)

        # The live services are gone; the recording is all there is on this domain now.
        ground = group.start("ground", [os.path.join(args.bin, "swap_ground"), "--http-port", "0"])
        group.wait_for_output(ground, "listening on http://", timeout=30)
        port = int(re.search(r"listening on http://[\d.]+:(\d+)/", ground.output()).group(1))
        group.wait_for_output(ground, "] ready", timeout=30)
        player = group.start("player", [os.path.join(args.bin, "swapctl"), "play", recording, "--rate", "0",
                                        "--linger", "30"], exits_by_itself=True)
        group.wait_for_output(player, "samples played", timeout=120)
        check("0 not decodable" in player.output(), f"play: {player.output()[-300:]}")

        shown_status = swapctl(group, "status", "--timeout", "20")
        print(shown_status.stdout)
        check(shown_status.returncode == 0, f"swapctl status exited with {shown_status.returncode}")
        mode, coverage, explored, flown, semantics = status_figures(shown_status.stdout)
        print(f"replayed: mode {mode}, coverage {coverage} %, explored {explored} m3, flown {flown} m, {semantics}")
        check(mode == live["mode"], f"replayed mode {mode}, live {live['mode']}")
        # One printed decimal (0.05) plus the drift between the exported status and the last one
        # recorded after it (meshing may still publish: within the 5e-4 the page is held to below).
        check(abs(coverage - 100 * live["mesh_coverage"]) < 0.101, f"replayed coverage {coverage}, live {live}")
        check(abs(explored - live["explored_volume_m3"]) < 0.51, f"replayed explored {explored}, live {live}")
        check(abs(flown - live["distance_flown_m"]) < 0.51, f"replayed distance {flown}, live {live}")
        check({s["id"]: s["phase"] for s in live["semantics"]} == {i: p for i, (p, _) in semantics.items()},
              f"replayed semantic phases {semantics}, live {live['semantics']}")
        state = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/api/state", timeout=10))
        shown = state["mission"]
        check(shown["mode"] == live["mode"], f"swap_ground shows mode {shown['mode']}, live {live['mode']}")
        check(abs(shown["semantic_coverage"] - live["mesh_coverage"]) < 5e-4,
              f"swap_ground shows coverage {shown['semantic_coverage']}, live {live['mesh_coverage']}")
        player.popen.send_signal(signal.SIGINT)
        group.expect_exit(player, 0, timeout=30)

        damaged_files(group, recording, recorded)
        replay_in_ground(group, recording, live)


def replay_in_ground(group, recording, live):
    """swap_ground --replay FILE.mcap: the page from the recording alone, no DDS."""
    ground = group.start("ground-replay", [os.path.join(args.bin, "swap_ground"), "--http-port", "0",
                                           "--replay", recording])
    group.wait_for_output(ground, "] ready", timeout=120)
    port = int(re.search(r"listening on http://[\d.]+:(\d+)/", ground.output()).group(1))
    shown = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/api/state", timeout=10))["mission"]
    print(f"swap_ground --replay {os.path.basename(recording)}: mode {shown['mode']}, "
          f"coverage {100 * shown['semantic_coverage']:.1f} %; {re.search(r'replay of recording.*', ground.output()).group(0)}")
    check(shown["mode"] == live["mode"], f"replayed recording shows mode {shown['mode']}, live {live['mode']}")
    check(abs(shown["semantic_coverage"] - live["mesh_coverage"]) < 5e-4,
          f"replayed recording shows coverage {shown['semantic_coverage']}, live {live['mesh_coverage']}")
    meshes = urllib.request.urlopen(f"http://127.0.0.1:{port}/api/meshes", timeout=30).read()
    check(all(f'"id":{x["id"]}'.encode() in meshes.replace(b" ", b"") for x in live["semantics"]),
          "the replayed recording's page lacks a semantic's mesh")


def played(output):
    return int(re.search(r"(\d+) samples played", output).group(1))


def damaged_files(group, recording, recorded):
    """Cut off, corrupt and foreign files: clear errors and exit codes, nothing played twice."""
    data = open(recording, "rb").read()
    cut = os.path.join(group.dir, "cut.mcap")
    open(cut, "wb").write(data[:len(data) // 2])
    p = swapctl(group, "play", cut, "--rate", "0", "--discovery", "0", timeout=120)
    check(p.returncode == 0 and "cut off" in p.stdout and 0 < played(p.stdout) < recorded,
          f"cut recording: {p.returncode} {p.stdout[-300:]}")
    info = swapctl(group, "info", cut)
    check(info.returncode == 0 and "no summary: cut off" in info.stdout, f"info of the cut file: {info.stdout[-300:]}")
    # One byte changed in the middle of the file, inside a chunk: an error there, after what came before.
    corrupt = os.path.join(group.dir, "corrupt.mcap")
    middle = len(data) // 2
    open(corrupt, "wb").write(data[:middle] + bytes([data[middle] ^ 0xFF]) + data[middle + 1:])
    p = swapctl(group, "play", corrupt, "--rate", "0", "--discovery", "0", timeout=120)
    check(p.returncode == 2 and "stopped there" in p.stdout and played(p.stdout) < recorded,
          f"corrupt recording: {p.returncode} {p.stdout[-400:]}")
    junk = os.path.join(group.dir, "junk.mcap")
    open(junk, "wb").write(b"not a recording at all\n" * 10)
    p = swapctl(group, "play", junk, "--discovery", "0")
    check(p.returncode == 2 and "not an MCAP file" in p.stdout, f"junk file: {p.returncode} {p.stdout}")
    p = swapctl(group, "info", junk)
    check(p.returncode == 2 and "not an MCAP file" in p.stdout, f"info of a junk file: {p.returncode} {p.stdout}")


def third_party_reads(recording, recorded, live):
    """Foxglove's readers: the indexed MCAP reader and the OMG IDL decoder, from the file alone."""
    info = json.loads(subprocess.run([os.path.join(args.bin, "swapctl"), "info", "--json", recording], check=True,
                                     stdout=subprocess.PIPE, text=True, timeout=60).stdout)
    check(info["indexed"] and info["messages"] == recorded, f"swapctl info: {info['messages']} of {recorded}")
    ours = {c["topic"]: c["messages"] for c in info["channels"] if c["messages"]}
    node = subprocess.run(["node", os.path.join(ROOT, "tests", "interop", "foxglove", "read_mcap.mjs"),
                           args.node_modules, recording], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=300)
    check(node.returncode == 0, f"the npm readers failed: {node.stdout[-1500:]}")
    theirs = json.loads(node.stdout)
    print(f"@mcap/core: {theirs['messages']} messages in {theirs['chunks']} chunks, {theirs['decoded']} decoded; "
          f"failures {theirs['failures']}")
    check(not theirs["failures"] and theirs["decoded"] == recorded, f"decode failures: {theirs['failures']}")
    check(theirs["counts"] == ours and theirs["statistics"] == ours, f"counts: npm {theirs['counts']}, swapctl {ours}")
    # The 3D scene went into the file beside the topics, in Foxglove's schemas.
    for topic in ["/scene/meshes", "/scene/paths", "/scene/camera", "/scene/map", "/tf"]:
        check(theirs["counts"].get(topic, 0) > 0, f"no {topic} in the recording: {theirs['counts']}")
    s = theirs["status"]
    check(MODES[s["mode"]] == live["mode"], f"decoded mode {MODES[s['mode']]}, live {live['mode']}")
    check(abs(s["semantic_coverage"] - live["mesh_coverage"]) < 5e-4 and
          abs(s["distance_flown"] - live["distance_flown_m"]) < 0.5,
          f"decoded status {s}, live {live}")
    check({x["id"]: PHASES[x["phase"]] for x in s["semantics"]} == {x["id"]: x["phase"] for x in live["semantics"]},
          f"decoded semantics {s['semantics']}, live {live['semantics']}")


run(test)
