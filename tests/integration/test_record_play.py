"""A small-world mission recorded with `swapctl record` replays with `swapctl play` into the
ground tools with the live run's final figures: `swapctl status` and swap_ground's /api/state
show the mode, coverage, explored volume, distance and semantic phases that the live run's own
report (mission.json, written by `swapctl export` at its end) holds. A recording cut off
mid-record plays up to its last whole record; a file that is no recording is refused (exit 2).

    test_record_play.py --bin DIR --world W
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
args = parser.parse_args()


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
        recording = os.path.join(group.dir, "mission.swaprec")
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
        live = json.load(open(os.path.join(out, "mission.json")))
        print(f"recorded {os.path.getsize(recording) / 1e6:.1f} MB; live: mode {live['mode']}, "
              f"coverage {100 * live['mesh_coverage']:.1f} %")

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

        # A recording cut off mid-record (the recorder killed) and a file that is none.
        cut = os.path.join(group.dir, "cut.swaprec")
        with open(recording, "rb") as f, open(cut, "wb") as g:
            g.write(f.read(os.path.getsize(recording) // 2))
        p = swapctl(group, "play", cut, "--rate", "0", "--discovery", "0", timeout=120)
        check(p.returncode == 0 and "ends mid-record" in p.stdout, f"cut recording: {p.returncode} {p.stdout[-300:]}")
        junk = os.path.join(group.dir, "junk.swaprec")
        open(junk, "wb").write(b"not a recording at all\n" * 10)
        p = swapctl(group, "play", junk, "--discovery", "0")
        check(p.returncode == 2 and "not a swap recording" in p.stdout, f"junk file: {p.returncode} {p.stdout}")


run(test)
