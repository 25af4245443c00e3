"""The Debian package is self-contained: built with CPack from this build tree, unpacked with
`dpkg-deb -x` into a temporary root, it runs a small-world mission using only the unpacked
files, from a working directory outside the source tree, while the source tree (and with it
the build tree's config link) is hidden from every process by an empty tmpfs mounted over it
in a private mount namespace. `strings` on the installed binaries finds no build path.

    test_package.py --build BUILD_DIR --source SOURCE_DIR
"""
import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import ProcessGroup, TestFailure, run  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--build", required=True)
parser.add_argument("--source", required=True)
parser.add_argument("--duration", type=float, default=600, help="[s] mission budget")
parser.add_argument("--min-coverage", type=float, default=85, help="[%] ground truth")
args = parser.parse_args()
source = os.path.realpath(args.source)
build = os.path.realpath(args.build)

SERVICES = ["swap_sim", "swap_mapping", "swap_meshing", "swap_planner", "swap_supervisor", "swap_ground",
            "swap_vehicle_px4", "swap_foxglove"]


def build_deb(out):
    r = subprocess.run(["cpack", "-G", "DEB", "--config", os.path.join(build, "CPackConfig.cmake"), "-B", out],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise TestFailure(f"cpack failed:\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}")
    debs = [f for f in os.listdir(out) if f.endswith(".deb")]
    if len(debs) != 1:
        raise TestFailure(f"expected one .deb in {out}, found {debs}")
    return os.path.join(out, debs[0])


def check_package(deb, root):
    subprocess.run(["dpkg-deb", "-x", deb, root], check=True)
    control = subprocess.run(["dpkg-deb", "-I", deb], capture_output=True, text=True, check=True).stdout
    for needed in ["conffiles", "postinst", "prerm", "postrm"]:
        if needed not in control:
            raise TestFailure(f"package control has no {needed}:\n{control}")
    # The maintainer scripts stop, disable and forget every unit shipped, none left behind.
    shipped = sorted(os.listdir(os.path.join(source, "deploy", "systemd")))
    for script, kinds in (("prerm", (".service", ".target")), ("postrm", (".service",))):
        text = open(os.path.join(source, "deploy", "debian", script)).read()
        missing = [u for u in shipped if u.endswith(kinds) and u not in text]
        if missing:
            raise TestFailure(f"deploy/debian/{script} does not name {missing}")
    conffiles = subprocess.run(["dpkg-deb", "--ctrl-tarfile", deb], capture_output=True, check=True).stdout
    for f in ["/etc/swap/mapping.yaml", "/etc/swap/swap.env"]:
        if f.encode() not in conffiles:
            raise TestFailure(f"{f} is not a conffile")
    for path in (["usr/bin/" + s for s in SERVICES + ["swapctl"]] +
                 ["usr/share/swap/dds/swap_profiles.xml", "usr/share/swap/worlds/small_test.yaml",
                  "etc/swap/planner.yaml", "etc/swap/sensor.yaml", "usr/share/swap/sensors/vlp-16.yaml",
                  "lib/systemd/system/swap-robot.target",
                  "lib/systemd/system/swap-ground.target", "lib/systemd/system/swap-sim.target",
                  "lib/systemd/system/swap-foxglove.service",
                  "etc/swap/vehicle_px4.yaml", "etc/swap/foxglove.yaml", "usr/share/swap/foxglove/swap-layout.json",
                  "usr/lib/sysusers.d/swap.conf",
                  "usr/share/swap/web/index.html", "usr/share/swap/web/vendor/three.module.js"]):
        if not os.path.exists(os.path.join(root, path)):
            raise TestFailure(f"the package has no {path}")
    # No build-machine path in any installed binary (config fallbacks are found at run time).
    for name in SERVICES + ["swapctl"]:
        text = subprocess.run(["strings", os.path.join(root, "usr/bin", name)], capture_output=True,
                              text=True, check=True).stdout
        for path in {source, build}:
            if path in text:
                line = next(l for l in text.splitlines() if path in l)
                raise TestFailure(f"{name} contains the build path {path}: '{line[:200]}'")
    print(f"package {os.path.basename(deb)}: {os.path.getsize(deb) / 1e6:.1f} MB, no build path in the binaries")


def hidden(argv):
    """argv run in a private mount namespace where the source tree is an empty tmpfs."""
    return ["unshare", "--mount", "--propagation", "private", "sh", "-c",
            f'mount -t tmpfs swap-hidden "{source}" && exec "$@"', "sh"] + [str(a) for a in argv]


def test():
    tmp = tempfile.mkdtemp(prefix="swap-package-")
    try:
        mission_from_package(tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def mission_from_package(tmp):
    deb = build_deb(os.path.join(tmp, "deb"))
    root = os.path.join(tmp, "root")
    check_package(deb, root)
    if os.path.exists("/etc/swap"):
        raise TestFailure("/etc/swap exists on this machine: the test could not tell its files from the package's")
    bin_dir = os.path.join(root, "usr/bin")
    work = os.path.join(tmp, "work")
    os.makedirs(work)
    os.chdir(work)  # relative world paths resolve under the package's share/swap, not here
    b = lambda name: os.path.join(bin_dir, name)
    with ProcessGroup("package", env={"SWAP_CLOCK": "sim"}) as group:
        # Nothing but the package: no profile, config or data-dir variable points anywhere.
        for var in ["SWAP_DDS_PROFILES", "SWAP_DATA_DIR"] + [f"SWAP_{s[5:].upper()}_CONFIG" for s in SERVICES]:
            group.env.pop(var, None)
        check = group.start("source-hidden", hidden(["sh", "-c", f'test -z "$(ls -A {source})"']), exits_by_itself=True)
        group.expect_exit(check, 0, timeout=10)
        world = "worlds/small_test.yaml"
        procs = {
            "mapping": group.start("mapping", hidden([b("swap_mapping"), "--world", world, "--state-dir", f"{work}/mapping"])),
            "meshing": group.start("meshing", hidden([b("swap_meshing"), "--state-dir", f"{work}/meshing"])),
            "planner": group.start("planner", hidden([b("swap_planner")])),
            "supervisor": group.start("supervisor", hidden([b("swap_supervisor"), "--auto-start", "--duration",
                                                            str(args.duration)])),
        }
        for p in procs.values():
            group.wait_for_output(p, "ready", timeout=60)
        sim = group.start("sim", hidden([b("swap_sim"), "--world", world, "--duration", str(args.duration + 60),
                                         "--out", f"{work}/sim", "--real-time-factor", "0", "--lidar-rate", "2"]),
                          exits_by_itself=True)
        group.wait_for_output(sim, "ready", timeout=60)
        group.wait_for_output(procs["supervisor"], "mission done", timeout=600)
        status = group.start("swapctl", hidden([b("swapctl"), "status", "--timeout", "5"]), exits_by_itself=True)
        group.expect_exit(status, 0, timeout=30)
        group.kill(sim, signal.SIGTERM)
        summary = json.load(open(f"{work}/sim/summary.json"))
        print(f"mission from the package: coverage {summary['coverage_percent']:.1f} %, "
              f"collisions {summary['collisions']}; swapctl: {status.output().strip().splitlines()[-1]}")
        if not os.path.exists(f"{work}/mapping/map.swapmap"):
            raise TestFailure("the mapping persisted nothing in its state directory")
        if summary["collisions"] != 0:
            raise TestFailure(f"{summary['collisions']} collisions")
        if summary["coverage_percent"] < args.min_coverage:
            raise TestFailure(f"coverage {summary['coverage_percent']:.1f} % < {args.min_coverage} %")


run(test)
