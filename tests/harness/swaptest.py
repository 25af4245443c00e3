"""Multi-process test harness: real service processes on a DDS domain unique to the test.

    with ProcessGroup("dds_roundtrip") as group:
        checker = group.start("checker", [probe, "check", "--config", cfg])
        group.wait_for_output(checker, "ready")
        publisher = group.start("publisher", [probe, "publish"])
        group.expect_exit(checker, 0, timeout=60)

Every process gets SWAP_DOMAIN_ID (a domain this test holds a lock on, so parallel tests never
see each other) and its own log file; `check_alive()` (called by every wait) fails the test as soon
as a process that should be running has died. On exit all processes are stopped (SIGTERM, then
SIGKILL) and their logs printed when the test failed.
"""

import fcntl
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from datetime import datetime


class TestFailure(Exception):
    pass


def check(condition, what):
    """Fails the test with `what` unless `condition` holds."""
    if not condition:
        raise TestFailure(what)


DOMAIN_LOCKS = os.path.join(tempfile.gettempdir(), "swap-test-domains")
# A swap participant refuses to start without an explicit SWAP_SECURITY (dds/security.hpp): the
# tests say off, except where they set it (the secure tests, and the one that checks the refusal).
os.environ.setdefault("SWAP_SECURITY", "off")
_held_domain = None


def unique_domain():
    """A DDS domain no other running test holds, the same one for every call in this process.

    Domains 1..200 (0 is left for interactive use, 201..232 for manual experiments). A domain is
    held by an flock on DOMAIN_LOCKS/<id>.lock until the test process exits (the kernel drops the
    lock even on SIGKILL); the C++ tests take the same locks. A pid-derived domain alone is not
    enough: two tests whose pids differ by a multiple of 200 met on one domain and saw each
    other's robots.
    """
    global _held_domain
    if _held_domain is None:
        os.makedirs(DOMAIN_LOCKS, exist_ok=True)
        for i in range(200):
            domain = 1 + (os.getpid() + i) % 200
            f = open(os.path.join(DOMAIN_LOCKS, f"{domain}.lock"), "w")
            try:
                fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                f.close()
                continue
            _held_domain = (domain, f)  # the open file keeps the lock
            break
        else:
            raise TestFailure(f"all 200 test DDS domains are held (locks in {DOMAIN_LOCKS})")
    return _held_domain[0]


def log_time(line):
    """Wall time of a service log line '[HH:MM:SS.mmm] ...' today, in seconds since the epoch."""
    stamp = re.match(r"\[(\d\d:\d\d:\d\d\.\d\d\d)\]", line).group(1)
    day = datetime.now().strftime("%Y-%m-%d")
    return datetime.strptime(f"{day} {stamp}", "%Y-%m-%d %H:%M:%S.%f").timestamp()


def config_copy(bin_dir, name, out_dir, **overrides):
    """A copy of the shipped config `name` (e.g. "supervisor") with top-level keys replaced, written
    to out_dir; returns its path, for the service's --config."""
    with open(os.path.join(bin_dir, "..", "share", "swap", f"{name}.yaml")) as f:
        text = f.read()
    for key, value in overrides.items():
        text, n = re.subn(rf"^{re.escape(key)}:.*$", f"{key}: {value}", text, flags=re.M)
        if n != 1:
            raise TestFailure(f"{name}.yaml has no top-level key {key}")
    path = os.path.join(out_dir, f"{name}.yaml")
    with open(path, "w") as f:
        f.write(text)
    return path


# ---- DDS-Security: a PKI made with tools/pki/swap_pki.py (tests with --secure)

REPO = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
PKI_TOOL = os.path.join(REPO, "tools", "pki", "swap_pki.py")
ACCESS_TABLE = os.path.join(REPO, "config", "security", "access.yaml")
# Every swap process of a mission with its role, and the operator swapctl acts as.
MISSION_IDENTITIES = [(n, "robot") for n in ["sim", "mapping", "planner", "supervisor"]] + \
    [("meshing", "ground"), ("ground", "ground"), ("foxglove", "ground"), ("operator", "operator")]


def make_pki(directory, identities=MISSION_IDENTITIES, tool=PKI_TOOL, table=ACCESS_TABLE, init=()):
    """init (with `init`'s extra args) + issue (name, role, extra args...) for each identity;
    TestFailure naming a failed step."""
    steps = [["init", directory, "--table", table, *init]]
    steps += [["issue", name, "--role", role, "--dir", directory, *extra] for name, role, *extra in identities]
    for step in steps:
        step = [str(a) for a in step]
        r = subprocess.run([sys.executable, tool] + step, capture_output=True, text=True)
        if r.returncode != 0:
            raise TestFailure(f"swap_pki.py {' '.join(step)}: exit {r.returncode}: {r.stderr.strip()}")


def secure_env(pki_dir):
    """The environment of a secure process (each its default identity)."""
    return {"SWAP_SECURITY": "on", "SWAP_PKI_DIR": pki_dir}


def mission_argv(bin_dir, world, out, state=None, duration=600, hold_timeout_s=120):
    """Command lines of a fault-test mission in `world`: every service persisting under `state`
    (default `out`), the simulator at twice the wall clock with a 2 Hz lidar writing to out/sim,
    and a supervisor whose hold timeout (simulated time) outlasts any restart on a loaded machine:
    the fault tests are about noticing, holding and resuming; the timeout has its unit test."""
    b = lambda name: os.path.join(bin_dir, name)
    state = state or out
    return {
        "mapping": [b("swap_mapping"), "--world", world, "--state-dir", f"{state}/mapping"],
        "meshing": [b("swap_meshing"), "--state-dir", f"{state}/meshing"],
        "planner": [b("swap_planner")],
        "supervisor": [b("swap_supervisor"), "--auto-start", "--duration", str(duration), "--state-dir",
                       f"{state}/supervisor", "--config",
                       config_copy(bin_dir, "supervisor", out, hold_timeout_s=hold_timeout_s)],
        "sim": [b("swap_sim"), "--world", world, "--duration", str(duration + 60), "--out", f"{out}/sim",
                "--real-time-factor", "2", "--lidar-rate", "2", "--state-dir", f"{state}/sim"],
    }


def start_mission(group, argv):
    """Starts mission_argv's services one by one (each ready before the next, the simulator last)
    and waits until the supervisor has started the mission; returns the processes by name."""
    procs = {}
    for n in ["mapping", "meshing", "planner", "supervisor", "sim"]:
        procs[n] = group.start(n, argv[n], exits_by_itself=(n == "sim"))
        group.wait_for_output(procs[n], "ready", timeout=60)
    group.wait_for_output(procs["supervisor"], "mission started", timeout=60)
    return procs


def finish_mission(group, supervisor, sim, out, min_coverage, label, timeout=600):
    """Waits for the end of a mission_argv mission, stops the simulator, prints `label: coverage
    ..., collisions ...; how it ended` and fails on a collision or less than min_coverage %.
    `timeout` [s wall] stays below the tests' CTest timeout (900 s), so that a mission that never
    ends fails with every process's log printed rather than being killed by CTest silently."""
    group.wait_for_output(supervisor, "mission done", timeout=timeout)
    group.kill(sim, signal.SIGTERM)
    with open(f"{out}/sim/summary.json") as f:
        summary = json.load(f)
    ended = supervisor.output().split("mission done")[1].splitlines()[0].strip(": ")
    print(f"{label}: coverage {summary['coverage_percent']:.1f} %, collisions {summary['collisions']}; {ended}")
    if summary["collisions"] != 0:
        raise TestFailure(f"{summary['collisions']} collisions")
    if summary["coverage_percent"] < min_coverage:
        raise TestFailure(f"coverage {summary['coverage_percent']:.1f} % < {min_coverage} %")
    return summary


# No `fastdds shm clean` here: with tests running in parallel it removes segments other live
# participants still write to, and Fast DDS 2.9.1 then crashes them (SIGSEGV in libfastrtps; the
# upstream fix of zombie-port cleanup came later). A killed process's files stay in /dev/shm; a
# restarted one skips its participant id (dds::participantPortsHeld), whose reset port its peers
# would never write to again.


class Process:
    def __init__(self, name, popen, log_path):
        self.name = name
        self.popen = popen
        self.log_path = log_path
        self.expected_exit = False

    def output(self):
        with open(self.log_path, "r", errors="replace") as f:
            return f.read()

    def running(self):
        return self.popen.poll() is None


class ProcessGroup:
    def __init__(self, test_name, domain=None, env=None):
        self.test_name = test_name
        self.domain = domain if domain is not None else unique_domain()
        self.dir = tempfile.mkdtemp(prefix=f"swap-{test_name}-")
        self.env = dict(os.environ)
        self.env["SWAP_DOMAIN_ID"] = str(self.domain)
        self.env["SWAP_FOXGLOVE_PORT"] = "0"  # a demo's Foxglove server on any free port: tests run side by side
        self.env.update(env or {})
        self.processes = []
        self.failed = False

    def __enter__(self):
        print(f"[{self.test_name}] domain {self.domain}, logs in {self.dir}", flush=True)
        return self

    def __exit__(self, exc_type, exc, tb):
        self.failed = self.failed or exc_type is not None
        self.stop_all()
        if self.failed:
            # The reason first: a CI excerpt of a long output keeps its head and tail only.
            if exc is not None:
                print(f"FAIL: {exc}", flush=True)
            for p in self.processes:
                print(f"----- {p.name} (exit {p.popen.returncode}) -----\n{p.output()[-6000:]}", flush=True)
        return False

    def start(self, name, argv, env=None, exits_by_itself=False):
        """Starts a process; one that `exits_by_itself` is not flagged when it ends."""
        log_path = os.path.join(self.dir, f"{name}.log")
        log = open(log_path, "w")
        full_env = dict(self.env)
        full_env.update(env or {})
        popen = subprocess.Popen([str(a) for a in argv], stdout=log, stderr=subprocess.STDOUT,
                                 env=full_env, stdin=subprocess.DEVNULL)
        proc = Process(name, popen, log_path)
        proc.expected_exit = exits_by_itself
        self.processes.append(proc)
        return proc

    def check_alive(self):
        for p in self.processes:
            if not p.expected_exit and not p.running():
                raise TestFailure(f"{p.name} died unexpectedly with exit code {p.popen.returncode}")

    def wait_until(self, predicate, timeout, what):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate():
                return
            self.check_alive()
            time.sleep(0.05)
        raise TestFailure(f"timed out after {timeout} s waiting for {what}")

    def wait_for_output(self, proc, text, timeout=30):
        self.wait_until(lambda: text in proc.output(), timeout, f"'{text}' from {proc.name}")

    def expect_exit(self, proc, code, timeout=60):
        proc.expected_exit = True
        deadline = time.monotonic() + timeout
        while proc.running() and time.monotonic() < deadline:
            self.check_alive()
            time.sleep(0.05)
        if proc.running():
            raise TestFailure(f"{proc.name} still running after {timeout} s")
        codes = tuple(code) if isinstance(code, (tuple, list, set)) else (code,)  # one exit code, or any of several
        if proc.popen.returncode not in codes:
            raise TestFailure(f"{proc.name} exited with {proc.popen.returncode}, expected {code}")

    def kill(self, proc, sig=signal.SIGKILL):
        proc.expected_exit = True
        if proc.running():
            proc.popen.send_signal(sig)
            proc.popen.wait(timeout=20)

    def stop_all(self):
        for p in self.processes:
            p.expected_exit = True
            if p.running():
                p.popen.send_signal(signal.SIGTERM)
        deadline = time.monotonic() + 10
        for p in self.processes:
            try:
                p.popen.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                p.popen.kill()
                p.popen.wait()


def run(test):
    """Runs `test()`; prints PASS/FAIL and exits with 0/1 (for CTest)."""
    try:
        test()
    except TestFailure as e:
        print(f"FAIL: {e}", flush=True)
        sys.exit(1)
    print("PASS", flush=True)
    sys.exit(0)


# ---- swap_ground's HTTP API (tests/integration/test_ground_view.py, test_security.py)


def page_token(port):
    """The command token swap_ground puts in its page, as the page's script reads it."""
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=10) as r:
        return re.search(r'<meta name="swap-csrf" content="([0-9a-f]+)">', r.read().decode()).group(1)


def http(port, path, body=None, raw=None, timeout=10, headers=None, token=True):
    """(status, parsed JSON or text) of a request to swap_ground; a POST carries the page's token."""
    data = raw if raw is not None else (json.dumps(body).encode() if body is not None else None)
    h = {"Content-Type": "application/json"} if data is not None else {}
    if data is not None and token:
        h["X-Swap-CSRF"] = page_token(port)
    h.update(headers or {})
    req = urllib.request.Request(f"http://127.0.0.1:{port}{path}", data=data, headers=h)
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            status, text = r.status, r.read().decode()
    except urllib.error.HTTPError as e:
        status, text = e.code, e.read().decode()
    try:
        return status, json.loads(text)
    except ValueError:
        return status, text
