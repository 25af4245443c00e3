"""swap_ground's web view (issue #18) of a real small-world mission, in headless Chromium.

A mission of real services runs in the small world; swap_ground (a Fast DDS participant) serves
its page on a free port. Checked:
- the JSON API fills from the mission (a semantic mesh with faces, the robot, the map);
- a pause sent through the page's POST /api/command is accepted by the supervisor;
- headless Chromium (WebGL on SwiftShader) draws a mesh, the robot and the voxels, and the page's
  mode and coverage equal what swapctl (another participant) reads from MissionStatus;
- bad requests get HTTP errors (malformed or unknown commands 400, unknown paths 404, a huge
  body 413) and swap_ground keeps running;
- `swap_ground --replay` of the report `swapctl export` wrote serves the same page from files.
With --secure every process runs with DDS-Security: the page, as the ground identity, still shows
the planned path and meshes, and its pause goes out as the operator identity (operator_identity).
Screenshots of both go to the test's directory (ground_live.png, ground_replay.png).

    test_ground_view.py --bin DIR --world W [--chromium PATH] [--out DIR]
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time
import urllib.error
import urllib.request

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import check, config_copy, http, make_pki, mission_argv, ProcessGroup, run, secure_env, start_mission  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True, help="directory of swap's binaries")
parser.add_argument("--world", required=True)
parser.add_argument("--chromium", default=shutil.which("chromium") or "chromium")
parser.add_argument("--out", help="where the screenshots go (default: the test's log directory)")
parser.add_argument("--secure", action="store_true",
                    help="DDS-Security on: the page as the ground identity, its commands as operator_identity")
args = parser.parse_args()

# Headless Chromium as root (CI) needs --no-sandbox; WebGL comes from SwiftShader (software).
CHROMIUM_FLAGS = ["--headless=new", "--no-sandbox", "--disable-gpu-sandbox", "--use-angle=swiftshader",
                  "--enable-unsafe-swiftshader", "--hide-scrollbars", "--no-first-run", "--disable-extensions",
                  "--window-size=1280,800"]


def start_ground(group, name, extra):
    proc = group.start(name, [os.path.join(args.bin, "swap_ground"), "--http-port", "0"] + extra)
    group.wait_for_output(proc, "listening on http://", timeout=30)
    port = int(re.search(r"listening on http://[\d.]+:(\d+)/", proc.output()).group(1))
    group.wait_for_output(proc, "] ready", timeout=30)
    return proc, port


def page_status(group, port, screenshot, budget_ms=2500):
    """The #status element's data-* attributes after Chromium ran the page for `budget_ms` of
    virtual time, and a screenshot of it (one Chromium run).

    The page polls (?poll=500) instead of holding /api/events open: an open stream never lets
    headless Chromium's virtual time run out, so --dump-dom would wait forever. The event stream
    itself is read by the test directly."""
    t0 = time.monotonic()
    r = subprocess.run([args.chromium] + CHROMIUM_FLAGS + [f"--virtual-time-budget={budget_ms}", "--dump-dom",
                                                           f"--screenshot={screenshot}",
                                                           f"http://127.0.0.1:{port}/?poll=500"],
                       capture_output=True, text=True, timeout=120)
    group.check_alive()
    m = re.search(r'<div id="status"([^>]*)>', r.stdout)
    check(m, f"no #status in Chromium's DOM (exit {r.returncode}): {r.stdout[-500:]} {r.stderr[-1500:]}")
    check(os.path.exists(screenshot) and os.path.getsize(screenshot) > 10000, f"no screenshot {screenshot}")
    print(f"screenshot: {screenshot} (Chromium ran {time.monotonic() - t0:.1f} s)")
    return dict(re.findall(r'data-([\w-]+)="([^"]*)"', m.group(1)))


def swapctl_status(group):
    """(mode, mesh coverage in %) as swapctl reads MissionStatus."""
    p = group.start("swapctl-status", [os.path.join(args.bin, "swapctl"), "status", "--timeout", "3"],
                    exits_by_itself=True)
    group.expect_exit(p, 0, timeout=30)
    text = p.output()
    mode = re.search(r"^mode\s+(\w+)", text, re.M).group(1)
    coverage = float(re.search(r"^coverage\s+([\d.]+) %", text, re.M).group(1))
    return mode, coverage


def check_page(st, mode, coverage_range, what, slack=0.0):
    check(st.get("ready") == "1" and st.get("error") == "", f"{what}: page not ready or in error: {st}")
    check(st.get("webgl") == "1", f"{what}: no WebGL in headless Chromium: {st}")
    check(int(st["meshes-drawn"]) >= 1 and int(st["mesh-faces"]) > 0, f"{what}: no mesh drawn: {st}")
    check(st["robot-drawn"] == "1", f"{what}: robot not drawn: {st}")
    check(int(st["voxels"]) > 0 and int(st["flown-points"]) >= 2, f"{what}: no voxels or flown path drawn: {st}")
    check(st["mode"] == mode, f"{what}: page shows mode {st['mode']}, MissionStatus says {mode}")
    # swapctl prints one decimal (within 0.05 of the value) and the page the fraction with four
    # (within 0.005 %): the page's value lies within 0.055 % (and the slack) of what swapctl printed.
    shown = 100 * float(st["coverage"])
    check(min(coverage_range) - 0.056 - slack <= shown <= max(coverage_range) + 0.056 + slack,
          f"{what}: page shows coverage {shown} %, MissionStatus said {coverage_range} %")


def test():
    with ProcessGroup("ground_view", env={"SWAP_CLOCK": "sim"}) as group:
        out = args.out or group.dir
        os.makedirs(out, exist_ok=True)
        t0 = time.monotonic()
        argv = mission_argv(args.bin, args.world, group.dir, duration=600)
        # Short exploration and hole coverage: inspection (and mesh coverage above 0, a real
        # number to compare) begins within seconds.
        argv["supervisor"][argv["supervisor"].index("--config") + 1] = config_copy(
            args.bin, "supervisor", group.dir, hold_timeout_s=120, exploration_time_s=20, hole_coverage_time_s=10)
        ground_extra = []
        if args.secure:
            make_pki(f"{group.dir}/pki")
            group.env.update(secure_env(f"{group.dir}/pki"))
            ground_extra = ["--config", config_copy(args.bin, "ground", group.dir, operator_identity="operator")]
        start_mission(group, argv)
        ground, port = start_ground(group, "ground", ground_extra)
        t_ground = time.monotonic()

        # The API fills from the mission: a mesh with faces, the robot, the map, a planned path,
        # some inspected mesh area. The mission status is null until swap_ground has received one.
        def filled():
            status, s = http(port, "/api/state")
            return (status == 200 and s["robot"] and s["map"]["ready"] and s["planned_path"]
                    and any(m["faces"] > 0 for m in s["meshes"])
                    and s["mission"] is not None and s["mission"]["semantic_coverage"] > 0.02)
        group.wait_until(filled, 90, "a mesh, the robot, the map, a planned path and coverage in /api/state")
        t_filled = time.monotonic() - t_ground

        # Pause through the page's command endpoint: the mode (and the coverage) then hold still
        # while the page and swapctl are compared.
        status, reply = http(port, "/api/command", {"command": "pause"})
        check(status == 200 and reply["accepted"], f"pause from the page: HTTP {status} {reply}")
        if args.secure:  # the supervisor names the page's operator identity, from its certificate
            check(reply.get("issuer", "").startswith("CN=operator,"), f"pause from the page: issuer {reply}")
        group.wait_until(lambda: http(port, "/api/state")[1]["mission"]["mode"] == "paused", 15, "mode paused")
        time.sleep(1.0)  # the last mesh revision in flight reaches both readers

        # Another site's page: no token, a foreign Origin, a rebound host name: refused.
        for what, kwargs, want in [("no token", {"token": False}, 403),
                                   ("foreign Origin", {"headers": {"Origin": "http://evil.example"}}, 403),
                                   ("rebound Host", {"headers": {"Host": "evil.example"}}, 421)]:
            got, reply = http(port, "/api/command", {"command": "abort"}, **kwargs)
            check(got == want, f"a command with {what}: HTTP {got} {reply}, expected {want}")
        # Bad input: HTTP errors, never a crash.
        for path, body, raw, want in [("/api/command", None, b"{not json", 400),
                                      ("/api/command", {"command": "selfdestruct"}, None, 400),
                                      ("/api/command", {"cmd": "start"}, None, 400),
                                      ("/api/command", None, b"x" * 100000, 413),
                                      ("/nope", None, None, 404),
                                      ("/static/../../../etc/passwd", None, None, 404)]:
            got, _ = http(port, path, body, raw)
            check(got == want, f"{path} {raw[:20] if raw else body}: HTTP {got}, expected {want}")
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/events", timeout=10) as r:
            first = r.read(64).decode()
        check(first.startswith("event: change\ndata: {"), f"/api/events began with {first!r}")
        group.check_alive()

        # Paused, the camera still marks faces: coverage may change a little while the page runs.
        # swapctl reads MissionStatus before and after; the page must show a value in between.
        mode_before, coverage_before = swapctl_status(group)
        # Three polls: each redraws the changed map, meshes and state (software WebGL, seconds each).
        st = page_status(group, port, os.path.join(out, "ground_live.png"), budget_ms=1500)
        mode, coverage = swapctl_status(group)
        check(mode_before == mode == "paused", f"swapctl: mode {mode_before}, then {mode}")
        # The share is not monotonic: a remesh adds faces not yet marked, so it may dip between
        # the two reads (CI saw 5.34 % on the page between two reads of 5.4 %). 0.3 points of slack.
        check_page(st, mode, (coverage_before, coverage), "live", slack=0.3)
        check(int(st["planned-points"]) >= 2, f"live: no planned path drawn: {st}")
        print(f"live page: mode {st['mode']}, coverage {100 * float(st['coverage']):.1f} % (swapctl: {mode}, "
              f"{coverage_before}..{coverage} %), {st['meshes-drawn']} meshes ({st['mesh-faces']} faces), {st['voxels']} voxels, "
              f"robot drawn, {st['flown-points']} flown / {st['planned-points']} planned points, "
              f"{st['services']} services alive; API filled {t_filled:.1f} s after swap_ground's start")

        # Replay: the report swapctl export writes, served from the files alone.
        report = os.path.join(group.dir, "report")
        export = group.start("swapctl-export", [os.path.join(args.bin, "swapctl"), "export", report, "--timeout", "20"],
                             exits_by_itself=True)
        group.expect_exit(export, 0, timeout=30)
        meshes = len([f for f in os.listdir(os.path.join(report, "meshes")) if f.endswith(".ply")])
        replay, replay_port = start_ground(group, "ground-replay", ["--replay", report])
        check("skipped" not in replay.output(), f"replay skipped files: {replay.output()}")
        status, reply = http(replay_port, "/api/command", {"command": "resume"})
        check(status == 409, f"a command to a replay: HTTP {status} {reply}, expected 409")
        exported = json.load(open(os.path.join(report, "mission.json")))
        st = page_status(group, replay_port, os.path.join(out, "ground_replay.png"))
        # The page writes the fraction with 4 decimals: compare it with the exported value itself
        # (rounding both to swapctl's one decimal can split them: 0.03949 vs 0.0395).
        check_page(st, exported["mode"], (100 * exported["mesh_coverage"],), "replay")
        check(abs(float(st["coverage"]) - exported["mesh_coverage"]) <= 0.00006,
              f"replay: page shows coverage {st['coverage']}, the report says {exported['mesh_coverage']}")
        check(st["source"] == "replay" and int(st["meshes-drawn"]) == meshes,
              f"replay page: {st}, {meshes} meshes exported")
        print(f"replay page: mode {st['mode']}, {st['meshes-drawn']} meshes, {st['voxels']} voxels, "
              f"{st['flown-points']} flown points")
        group.check_alive()
        print(f"wall time {time.monotonic() - t0:.1f} s")

run(test)
