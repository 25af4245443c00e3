"""The systemd units of deploy/systemd: valid for systemd (`systemd-analyze verify`, offline,
against an install tree), hardened (`systemd-analyze security --offline=yes` rates every
service 4.0 or lower, "OK"), and consistent with what swap needs from them.

    test_units.py [--units DIR] [--root DIR] [--max-exposure 4.0]

--units  the unit files (default: deploy/systemd of this source tree).
--root   an install tree holding usr/bin/swap_* (`cmake --install BUILD --prefix /usr` into a
         DESTDIR, or `dpkg-deb -x swap_*.deb DIR`); default `/`, the package installed on this
         host. The ExecStart= binaries are checked as they are: the real, executable programs.

How verify is run offline: `systemd-analyze verify` checks that every ExecStart= binary exists
and is executable, under --root=DIR if given. An install tree holds no sysinit.target, which
every service requires through its default dependencies, so verify on the bare tree fails with
"Unit sysinit.target not found". The test therefore builds a scratch root: the real binaries of
the tree (hard-linked or copied, modes kept), the unit files under test in lib/systemd/system,
and a few of this host's own systemd units (sysinit.target, network-online.target,
multi-user.target, ...) in usr/lib/systemd/system; then runs
`systemd-analyze verify --root=SCRATCH UNIT` once per unit, by unit name (with --root, a path
argument is looked up by its name inside the root).

verify exits 0 even when it prints "Unknown key ..., ignoring" or "Failed to parse ...,
ignoring" (settings silently dropped: a hardening option that does not apply), so any output
at all is a failure here. In a container whose PID 1 is not systemd it prints nothing for good
units (its "Failed to read $container of PID 1" appears only with SYSTEMD_LOG_LEVEL=debug).

If the tree holds installed units (lib/systemd/system or usr/lib/systemd/system), they must be
byte-identical to --units and not executable.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from swaptest import TestFailure, run  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser()
parser.add_argument("--units", default=os.path.join(HERE, "..", "..", "deploy", "systemd"))
parser.add_argument("--root", default="/")
parser.add_argument("--max-exposure", type=float, default=4.0)
args = parser.parse_args()

# Role targets and the services each must start.
TARGETS = {
    "swap-robot.target": {"swap-vehicle-px4.service", "swap-mapping.service", "swap-planner.service",
                          "swap-supervisor.service"},
    "swap-sim.target": {"swap-sim.service"},
    "swap-ground.target": {"swap-meshing.service", "swap-ground.service", "swap-foxglove.service"},
}
SERVICES = ["sim", "vehicle-px4", "mapping", "meshing", "planner", "supervisor", "ground", "foxglove"]
PERSISTENT = {"mapping", "meshing"}  # persistence on by default: --state-dir %S/swap/<name>
# The host's own units the swap units refer to (default dependencies, network-online.target).
HOST_UNITS = ["sysinit.target", "basic.target", "shutdown.target", "network-online.target",
              "network.target", "multi-user.target", "local-fs.target", "swap.target",
              "sockets.target", "paths.target", "timers.target", "slices.target"]
HOST_UNIT_DIRS = ["/usr/lib/systemd/system", "/lib/systemd/system"]


def parse_unit(path):
    """{section: {key: [values in order]}}; comments, continuation lines, empty resets."""
    sections, section, pending = {}, None, ""
    with open(path) as f:
        for raw in f:
            line = raw.rstrip("\n")
            if not pending and (not line.strip() or line.lstrip()[0] in "#;"):
                continue
            if line.endswith("\\"):
                pending += line[:-1] + " "
                continue
            line, pending = (pending + line).strip(), ""
            if line.startswith("[") and line.endswith("]"):
                section = sections.setdefault(line[1:-1], {})
                continue
            if section is None or "=" not in line:
                raise TestFailure(f"{path}: cannot parse line '{line}'")
            key, value = (s.strip() for s in line.split("=", 1))
            if value == "":
                section[key] = [""]
            else:
                section.setdefault(key, []).append(value)
    return sections


def last(unit, section, key):
    values = unit.get(section, {}).get(key)
    return values[-1] if values else None


def words(unit, section, key):
    out = []
    for v in unit.get(section, {}).get(key, []):
        out = [] if v == "" else out + v.split()
    return out


def check_service(name, path):
    u = parse_unit(path)
    svc = f"swap-{name}.service"
    expect = {
        "Type": "notify", "NotifyAccess": "main", "User": "swap", "Group": "swap",
        "RemoveIPC": "no", "Restart": "on-failure", "StateDirectory": f"swap/{name}",
        "StateDirectoryMode": "0750", "WorkingDirectory": f"%S/swap/{name}",
        "EnvironmentFile": "-/etc/swap/swap.env", "UMask": "0027", "NoNewPrivileges": "yes",
        # keys: no core dumps, nothing executed from writable places, peers by address only
        "LimitCORE": "0", "NoExecPaths": "/", "ExecPaths": "/usr", "IPAddressDeny": "any",
    }
    for key, want in expect.items():
        got = last(u, "Service", key)
        if got != want:
            raise TestFailure(f"{svc}: {key}={got}, expected {want}")
    if "2" not in words(u, "Service", "RestartPreventExitStatus"):
        raise TestFailure(f"{svc}: RestartPreventExitStatus= does not hold 2 (config errors would restart in a loop)")
    for key in ["MemoryMax", "MemoryHigh", "WatchdogSec"]:
        if not last(u, "Service", key):
            raise TestFailure(f"{svc}: no {key}=")
    if last(u, "Service", "DynamicUser") not in (None, "no"):
        raise TestFailure(f"{svc}: DynamicUser= (a uid per unit breaks shared memory between services)")
    exec_start = last(u, "Service", "ExecStart") or ""
    argv = exec_start.lstrip("-@:+!").split()
    binary = f"/usr/bin/swap_{name.replace('-', '_')}"  # swap-vehicle-px4.service runs swap_vehicle_px4
    if not argv or argv[0] != binary:
        raise TestFailure(f"{svc}: ExecStart={exec_start}, expected {binary}")
    if name in PERSISTENT and f"--state-dir %S/swap/{name}" not in " ".join(argv):
        raise TestFailure(f"{svc}: ExecStart= lacks --state-dir %S/swap/{name} (persistence off)")
    if "multi-user.target" not in words(u, "Install", "WantedBy"):
        raise TestFailure(f"{svc}: not WantedBy=multi-user.target (cannot be enabled on its own)")
    return u


def check_targets(units_dir, services):
    for target, required in TARGETS.items():
        path = os.path.join(units_dir, target)
        if not os.path.exists(path):
            raise TestFailure(f"no {target} in {units_dir}")
        t = parse_unit(path)
        if "multi-user.target" not in words(t, "Install", "WantedBy"):
            raise TestFailure(f"{target}: not WantedBy=multi-user.target")
        wants = set(words(t, "Unit", "Wants")) | set(words(t, "Unit", "Requires"))
        if not required <= wants:
            raise TestFailure(f"{target}: wants {sorted(wants)}, missing {sorted(required - wants)}")
        for w in wants:
            if not os.path.exists(os.path.join(units_dir, w)):
                raise TestFailure(f"{target} wants {w}, which is not in {units_dir}")
        for w in wants & set(services):
            if target not in words(services[w], "Unit", "PartOf"):
                raise TestFailure(f"{w}: no PartOf={target} (stopping the target would leave it running)")
    for name in services:
        owners = [t for t in TARGETS if name in set(words(parse_unit(os.path.join(units_dir, t)), "Unit", "Wants"))]
        if len(owners) != 1:
            raise TestFailure(f"{name} is wanted by {owners or 'no target'}; expected exactly one role target")


def installed_units_dir(root):
    if os.path.realpath(root) == "/":
        return None  # this host's own units are not the ones under test
    for d in ["lib/systemd/system", "usr/lib/systemd/system"]:
        p = os.path.join(root, d)
        if any(f.startswith("swap-") for f in (os.listdir(p) if os.path.isdir(p) else [])):
            return p
    return None


def scratch_root(units_dir, unit_files, services, root):
    scratch = tempfile.mkdtemp(prefix="swap-units-root-")
    own = os.path.join(scratch, "lib/systemd/system")
    host = os.path.join(scratch, "usr/lib/systemd/system")
    os.makedirs(own)
    os.makedirs(host)
    for f in unit_files:
        shutil.copy2(os.path.join(units_dir, f), own)
    found = set()
    for name in HOST_UNITS:
        for d in HOST_UNIT_DIRS:
            p = os.path.join(d, name)
            if os.path.isfile(p) and name not in found:
                shutil.copy2(p, host)
                found.add(name)
    if "sysinit.target" not in found:
        raise TestFailure(f"this host has no systemd units ({', '.join(HOST_UNIT_DIRS)}): install systemd")
    for unit in services.values():
        binary = (last(unit, "Service", "ExecStart") or "").lstrip("-@:+!").split()[0]
        src = os.path.join(root, binary.lstrip("/"))
        if os.path.exists(src):  # missing: verify reports it ("is not executable")
            dst = os.path.join(scratch, binary.lstrip("/"))
            os.makedirs(os.path.dirname(dst), exist_ok=True)
            try:
                os.link(os.path.realpath(src), dst)  # same file, same mode
            except OSError:
                shutil.copy2(os.path.realpath(src), dst)
    return scratch


def verify(scratch, unit):
    r = subprocess.run(["systemd-analyze", "verify", f"--root={scratch}", unit],
                       capture_output=True, text=True, cwd=scratch)
    out = (r.stdout + r.stderr).strip()
    if r.returncode != 0 or out:
        raise TestFailure(f"systemd-analyze verify {unit} (exit {r.returncode}):\n{out}")


def exposure(path):
    r = subprocess.run(["systemd-analyze", "security", "--offline=yes", path], capture_output=True, text=True)
    m = re.search(r"Overall exposure level for (\S+): (\d+(?:\.\d+)?) (\S+)", r.stdout)
    if not m:
        raise TestFailure(f"systemd-analyze security {path}: no overall exposure level (exit {r.returncode}):\n"
                          f"{r.stdout[-2000:]}{r.stderr[-2000:]}")
    return float(m.group(2)), m.group(3)


def test():
    if not shutil.which("systemd-analyze"):
        raise TestFailure("systemd-analyze not found (Debian package systemd)")
    units_dir = os.path.realpath(args.units)
    root = os.path.realpath(args.root)
    unit_files = sorted(f for f in os.listdir(units_dir) if f.startswith("swap-") and f.endswith((".service", ".target")))
    for name in SERVICES:
        if f"swap-{name}.service" not in unit_files:
            raise TestFailure(f"no swap-{name}.service in {units_dir}")
    for f in unit_files:
        if os.stat(os.path.join(units_dir, f)).st_mode & 0o111:
            raise TestFailure(f"{f} is executable (install unit files 0644)")
    services = {f"swap-{n}.service": check_service(n, os.path.join(units_dir, f"swap-{n}.service")) for n in SERVICES}
    check_targets(units_dir, services)

    installed = installed_units_dir(root)
    if installed:
        for f in unit_files:
            p = os.path.join(installed, f)
            if not os.path.exists(p):
                raise TestFailure(f"the install tree has no {f} in {installed}")
            if open(p, "rb").read() != open(os.path.join(units_dir, f), "rb").read():
                raise TestFailure(f"installed {p} differs from {units_dir}/{f}")
            if os.stat(p).st_mode & 0o111:
                raise TestFailure(f"installed {p} is executable (install unit files 0644)")

    scratch = scratch_root(units_dir, unit_files, services, root)
    try:
        for f in unit_files:
            verify(scratch, f)
        rows = []
        for f in unit_files:
            if not f.endswith(".service"):
                continue
            score, level = exposure(os.path.join(scratch, "lib/systemd/system", f))
            u = services.get(f) or parse_unit(os.path.join(units_dir, f))
            rows.append((f, score, level, last(u, "Service", "MemoryHigh"), last(u, "Service", "MemoryMax"),
                         last(u, "Service", "StateDirectory")))
    finally:
        shutil.rmtree(scratch, ignore_errors=True)

    print(f"systemd-analyze verify: {len(unit_files)} units OK against {root}"
          + (f" (installed units identical to {units_dir})" if installed else ""))
    print(f"{'unit':<26} {'exposure':>8}  {'level':<7} {'MemoryHigh':>10} {'MemoryMax':>9}  state")
    for f, score, level, high, mx, state in rows:
        print(f"{f:<26} {score:>8.1f}  {level:<7} {high:>10} {mx:>9}  /var/lib/{state}")
    worst = [r for r in rows if r[1] > args.max_exposure]
    if worst:
        raise TestFailure(", ".join(f"{r[0]} exposure {r[1]} > {args.max_exposure}" for r in worst))


run(test)
