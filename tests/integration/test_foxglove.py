"""Foxglove's own WebSocket client sees a live small-world mission through swap_foxglove.

`tools/swap demo` starts swap_foxglove beside the mission; mid-mission a @foxglove/ws-protocol
client (tests/interop/foxglove/live_client.mjs) connects with Foxglove's subprotocol, subscribes
to the mission status and the 3D scene, and decodes every message with
@foxglove/omgidl-serialization from the advertised `omgidl` schemas. It must see every swap
topic advertised, the status as `swapctl status` prints it at the same moment (mode, semantics,
coverage within what changes in between), a mesh entity per semantic with triangles, the occupied
map, both paths, and the world -> base_link and world -> camera frames. Commands: the demo's
server offers no client publishing; one with `commands: true` refuses an unconfirmed command and
obeys a confirmed one (the mission pauses).

    test_foxglove.py --bin DIR --world W --node-modules DIR
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import check, ProcessGroup, run  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")

parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--world", required=True)
parser.add_argument("--node-modules", required=True)
args = parser.parse_args()
MODES = re.search(r"enum MissionMode \{([^}]*)\}", open(os.path.join(ROOT, "idl", "mission.idl")).read()).group(1)
MODES = [m.strip()[len("MODE_"):].lower() for m in MODES.split(",") if m.strip()]


def wait_for(predicate, timeout, what):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.5)
    raise AssertionError(f"timed out waiting for {what}")


def publish(url, command):
    """What swap_foxglove answers a Foxglove client that publishes `command` on /swap/command."""
    p = subprocess.run(["node", os.path.join(ROOT, "tests", "interop", "foxglove", "publish_command.mjs"),
                        args.node_modules, url, json.dumps(command)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True, timeout=60)
    check(p.returncode == 0, f"the publishing client failed: {p.stdout[-800:]}")
    return json.loads(p.stdout)


def commands(group, url, status_text):
    """Off by default (no clientPublish); on, a command needs its confirmation and then is obeyed."""
    off = publish(url, {"command": "pause", "confirm": "pause"})
    check("clientPublish" not in off["capabilities"] and any(s["level"] == 2 for s in off["statuses"]),
          f"commands off: {off}")
    config = os.path.join(group.dir, "foxglove-commands.yaml")
    with open(os.path.join(ROOT, "config", "foxglove.yaml")) as f:
        open(config, "w").write(f.read().replace("commands: false", "commands: true"))
    server = group.start("foxglove-commands", [os.path.join(args.bin, "swap_foxglove"), "--config", config, "--port", "0"])
    group.wait_for_output(server, "] ready", timeout=60)
    on_url = re.search(r"server on (ws://\S+)", server.output()).group(1)
    unconfirmed = publish(on_url, {"command": "pause"})
    check("clientPublish" in unconfirmed["capabilities"] and
          any(s["level"] == 2 and "confirm" in s["message"] for s in unconfirmed["statuses"]),
          f"an unconfirmed command: {unconfirmed}")
    sent = publish(on_url, {"command": "pause", "confirm": "pause"})
    print(f"Foxglove command: {sent['statuses']}")
    check(any(s["message"].startswith("sent pause") for s in sent["statuses"]), f"a confirmed command: {sent}")
    wait_for(lambda: re.search(r"^mode\s+paused", status_text(), re.M), 30, "the mission paused from Foxglove")


def test():
    with ProcessGroup("foxglove") as group:
        out = os.path.join(group.dir, "demo")
        demo_log = open(os.path.join(group.dir, "demo.log"), "w")
        demo = subprocess.Popen([sys.executable, os.path.join(ROOT, "tools", "demo.py"), "--world", args.world,
                                 "--duration", "600", "--bin", args.bin, "--out", out, "--quiet",
                                 "--real-time-factor", "2"], env=group.env, stdout=demo_log, stderr=subprocess.STDOUT)
        try:
            log = os.path.join(out, "logs", "foxglove.log")
            url = wait_for(lambda: os.path.exists(log) and re.search(r"server on (ws://\S+)", open(log).read()), 120,
                           "swap_foxglove's address").group(1)
            # Mid-mission: meshes exist once the supervisor inspects.
            status_text = lambda: subprocess.run([os.path.join(args.bin, "swapctl"), "status", "--timeout", "5"],
                                                 env=group.env, stdout=subprocess.PIPE, text=True, timeout=30).stdout
            wait_for(lambda: re.search(r"^semantic \d+\s+(inspection|inspected)", status_text(), re.M), 300,
                     "a semantic in inspection")
            before = status_text()
            client = subprocess.run(["node", os.path.join(ROOT, "tests", "interop", "foxglove", "live_client.mjs"),
                                     args.node_modules, url, "6"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                    text=True, timeout=60)
            after = status_text()
            check(client.returncode == 0, f"the Foxglove client failed: {client.stdout[-1500:]}")
            seen = json.loads(client.stdout)
            print(f"Foxglove client: {len(seen['topics'])} channels, counts {seen['counts']}, meshes {seen['meshes']}, "
                  f"frames {seen['frames']}, map {seen['map_points']} points, paths {seen['paths']}")
            check(not seen["failures"], f"decode failures: {seen['failures']}")
            for topic in ["swap/mission/status", "swap/vehicle/state", "swap/semantic/mesh", "swap/map/snapshot",
                          "swap/sensor/cloud", "/scene/meshes", "/scene/paths", "/scene/camera", "/scene/map", "/tf"]:
                check(topic in seen["topics"], f"{topic} not advertised: {seen['topics']}")
            s = seen["status"]
            check(s is not None, "no mission status decoded")
            # The mission goes on while the client listens: its last status lies between what
            # swapctl printed just before and just after (one printed decimal either side).
            modes = {re.search(r"^mode\s+(\S+)", t, re.M).group(1) for t in (before, after)}
            coverages = [float(re.search(r"^coverage\s+([\d.]+) %", t, re.M).group(1)) for t in (before, after)]
            ids = sorted(int(i) for i in re.findall(r"^semantic (\d+)", after, re.M))
            check(MODES[s["mode"]] in modes, f"Foxglove mode {MODES[s['mode']]}, swapctl {modes}")
            check(min(coverages) - 0.06 <= 100 * s["semantic_coverage"] <= max(coverages) + 0.06,
                  f"Foxglove coverage {100 * s['semantic_coverage']:.2f} %, swapctl {coverages}")
            check(sorted(s["semantics"]) == ids, f"Foxglove semantics {s['semantics']}, swapctl {ids}")
            check(len(seen["meshes"]) == len(ids) and all(n >= 3 for n in seen["meshes"].values()),
                  f"mesh entities {seen['meshes']} for semantics {ids}")
            check({"world->base_link", "world->camera"} <= set(seen["frames"]), f"frames {seen['frames']}")
            check(seen["map_points"] > 100, f"map points {seen['map_points']}")
            check(seen["paths"].get("path/flown", 0) >= 2, f"paths {seen['paths']}")
            check(seen["counts"].get("/scene/camera", 0) >= 5, f"camera frustum messages {seen['counts']}")
            commands(group, url, status_text)
        finally:
            demo.terminate()
            demo.wait(timeout=60)


run(test)
