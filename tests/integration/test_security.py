"""DDS-Security, the negative matrix: real participants, real certificates, no mocks.

The test makes its own PKI with tools/pki/swap_pki.py (the real access table) and a second,
foreign PKI, starts the robot side with SWAP_SECURITY=on (simulator in the small world, mapping,
planner, meshing, supervisor without --auto-start) and then tries, row by row:

  1 no certificate        swapctl with security off: no status, its abort never arrives
  2 foreign CA            a foreign PKI's operator: its abort has no effect, the robot's logs say
                          why; the foreign certificate in a copy of the real PKI: exit 2 locally
  3 expired certificate   exit 2, "expired", names cert.pem
  4 tampered permissions  one byte of the grant flipped: exit 2, names permissions.p7s, signature
 10 another site's domain an operator of another site (the same CAs, `init --ca-from`, its grant
                          for another domain) on this site's domain: exit 2 naming the domains;
                          valid on its own (the robot side's PKI is made for the test's domain)
  5 no write permission   a valid ground identity (viewer): its abort has no effect, exit 1
  6 authorised operator   start, pause, resume, home: exit 0, the mode follows, the supervisor
                          logs the authenticated identity
  9 ground station        swap_ground as the ground identity: its page shows the planned path; its
                          command buttons answer 403 naming why, unless operator_identity names an
                          operator, whose identity the supervisor then records for the command
  8 revoked certificate   an operator revoked (keyCompromise) before the robot side started, on a
                          host that still has the PKI from before the revocation (so it starts):
                          its abort has no effect, the robot's logs say "certificate revoked"
  7 passive capture       (--part capture, needs root) robot and ground in two network namespaces
                          over a veth pair; an AF_PACKET capture on the ground's veth finds known
                          payload text with security off (control) and none of it with security on

Negative commands are sent while the mission is running but paused: an abort that got through
would end it, so "mode still paused" and "the supervisor logged no abort" show it did not.
Each row prints one line of what it saw; the test fails if any row fails.
"""
import argparse
import functools
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "harness"))
from twohosts import TwoHosts  # noqa: E402
import swaptest  # noqa: E402
from swaptest import ProcessGroup, TestFailure, config_copy, http, run  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser()
parser.add_argument("--bin", required=True)
parser.add_argument("--world", required=True)
parser.add_argument("--pki-tool", default=os.path.join(HERE, "..", "..", "tools", "pki", "swap_pki.py"))
parser.add_argument("--table", default=None, help="access table (default: config/security/access.yaml beside the tool)")
parser.add_argument("--part", choices=["all", "matrix", "capture"], default="all",
                    help="matrix: rows 1-6 on one host; capture: row 7 (root, network namespaces)")
parser.add_argument("--deny-timeout", type=float, default=3, help="[s] how long a denied swapctl waits")
parser.add_argument("--capture-seconds", type=float, default=2, help="[s] capture after the payloads crossed")
args = parser.parse_args()
b = lambda name: os.path.join(args.bin, name)
TABLE = args.table or os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(args.pki_tool)),
                                                    "..", "..", "config", "security", "access.yaml"))
HOST = socket.gethostname()
OPERATOR = {"CN": "operator", "OU": "operator", "O": "swap"}


# ---------------------------------------------------------------- PKI


def pki(*argv):
    r = subprocess.run([sys.executable, args.pki_tool] + [str(a) for a in argv], capture_output=True, text=True)
    if r.returncode != 0:
        raise TestFailure(f"swap_pki.py {' '.join(map(str, argv))}: exit {r.returncode}: {r.stderr.strip()}")
    return r.stdout


# init + issue, with this test's tool and table
make_pki = functools.partial(swaptest.make_pki, tool=args.pki_tool, table=TABLE)


def copy_public(src, dst):
    """What a host gets: the CA certificates, the revocation list, the governance and the identities,
    never a CA key."""
    os.makedirs(dst)
    for f in ["identity_ca.pem", "identity_crl.pem", "permissions_ca.pem", "governance.p7s"]:
        shutil.copy(os.path.join(src, f), dst)
    shutil.copytree(os.path.join(src, "identities"), os.path.join(dst, "identities"))


def in_parallel(*jobs):
    errors = []

    def wrap(job):
        try:
            job()
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=wrap, args=(j,)) for j in jobs]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if errors:
        raise errors[0]


def subject(text):
    """{'CN': .., 'OU': .., 'O': ..} of a subject printed as RFC 2253 or as OpenSSL's /O=../CN=.."""
    text = text.strip()
    parts = text[1:].split("/") if text.startswith("/") else text.split(",")
    return dict(p.strip().split("=", 1) for p in parts if "=" in p)


# ---------------------------------------------------------------- processes


class Runner:
    """Runs swapctl (and other short-lived processes) in a ProcessGroup, one log file each."""

    def __init__(self, group):
        self.group = group
        self.n = 0

    def run(self, name, argv, env=None, timeout=60):
        self.n += 1
        p = self.group.start(f"{self.n:02d}-{name}", argv, env=env, exits_by_itself=True)
        return p, timeout

    def wait(self, started):
        p, timeout = started
        deadline = time.monotonic() + timeout
        while p.running() and time.monotonic() < deadline:
            self.group.check_alive()
            time.sleep(0.05)
        if p.running():
            self.group.kill(p)
            raise TestFailure(f"{p.name} still running after {timeout} s")
        return p.popen.returncode, p.output().strip()

    def __call__(self, name, argv, env=None, timeout=60):
        return self.wait(self.run(name, argv, env, timeout))


def first_line(text, pattern=None):
    for line in text.splitlines():
        if pattern is None or re.search(pattern, line):
            return line.strip()
    return ""


def expect(cond, message):
    if not cond:
        raise TestFailure(message)


rows = []  # (number, name, ok, line)


def row(number, name, fn):
    try:
        line = fn()
        rows.append((number, name, True, line))
        print(f"row {number} {name}: PASS: {line}", flush=True)
    except TestFailure as e:
        rows.append((number, name, False, str(e)))
        print(f"row {number} {name}: FAIL: {e}", flush=True)


# ---------------------------------------------------------------- swap_ground (row 9)


def ground_json(port, path, timeout=60):
    """GET path as JSON, waiting (up to timeout) for a planned path to arrive."""
    deadline = time.monotonic() + timeout
    while True:
        try:
            status, state = http(port, path)
        except OSError:
            status, state = None, None
        if status == 200 and isinstance(state, dict) and state.get("planned_path") and state.get("meshes"):
            return state
        if time.monotonic() > deadline:
            return state if isinstance(state, dict) else None
        time.sleep(1)


def ground_command(port, command):
    """(HTTP status, JSON) of the page's POST /api/command, with the page's token."""
    return http(port, "/api/command", {"command": command}, timeout=30)


# ---------------------------------------------------------------- rows 1-6


def matrix():
    with ProcessGroup("security", env={"SWAP_CLOCK": "sim", "SWAP_SECURITY": "on"}) as group:
        for var in ["SWAP_IDENTITY", "SWAP_DDS_PARTICIPANT", "SWAP_DDS_PEERS"]:
            group.env.pop(var, None)
        out = group.dir
        real, foreign = f"{out}/pki", f"{out}/foreign-pki"
        t0 = time.monotonic()
        in_parallel(
            lambda: make_pki(real, [(n, "robot") for n in ["sim", "mapping", "planner", "supervisor"]] +
                             [("meshing", "ground"), ("operator", "operator"), ("viewer", "ground"),
                              ("expired", "operator", "--not-before", "2020-01-01", "--not-after", "2021-01-01"),
                              ("stolen", "operator"), ("ground", "ground")],
                             init=["--domain", group.domain]),  # the site's domain alone (row 10)
            lambda: make_pki(foreign, [("operator", "operator")]))
        # A laptop keeps the PKI as it was; then its operator identity is revoked, before the
        # robot side starts (Fast DDS reads the revocation list when a participant is created).
        stale = f"{out}/pki-before-revocation"
        copy_public(real, stale)
        pki("revoke", "stolen", "--dir", real, "--reason", "keyCompromise")
        print(f"PKI made in {time.monotonic() - t0:.1f} s: {real}, foreign {foreign}", flush=True)
        group.env["SWAP_PKI_DIR"] = real

        # The robot side, security on (every service its own identity by default).
        services = {
            "mapping": [b("swap_mapping"), "--world", args.world, "--state-dir", f"{out}/mapping"],
            "meshing": [b("swap_meshing"), "--state-dir", f"{out}/meshing"],
            "planner": [b("swap_planner")],
            # State dirs as deployed: a service that restarts its participant (self-heal) resumes.
            "supervisor": [b("swap_supervisor"), "--state-dir", f"{out}/supervisor"],
        }
        procs = {n: group.start(n, argv) for n, argv in services.items()}
        sim = group.start("sim", [b("swap_sim"), "--world", args.world, "--out", f"{out}/sim",
                                  "--real-time-factor", "2", "--lidar-rate", "2", "--state-dir", f"{out}/sim-state"])
        procs["sim"] = sim
        supervisor = procs["supervisor"]
        # Two ground stations (row 9), from the start so that they see the planned paths.
        grounds = {}
        for label, overrides in [("ground", {}), ("ground-operator", {"operator_identity": "operator"})]:
            os.makedirs(f"{out}/{label}", exist_ok=True)
            config = config_copy(args.bin, "ground", f"{out}/{label}", http_port=0, **overrides)
            grounds[label] = group.start(label, [b("swap_ground"), "--config", config])
        ctl = Runner(group)
        swapctl = b("swapctl")

        def as_(identity, pki_dir=real, security="on"):
            return {"SWAP_SECURITY": security, "SWAP_PKI_DIR": pki_dir, "SWAP_IDENTITY": identity}

        # Local rows first (no network needed) while the services come up.
        def local_rejection(identity, pki_dir, file, *words):
            rc, text = ctl(f"local-{identity}", [swapctl, "status", "--timeout", "2"], as_(identity, pki_dir))
            line = first_line(text, re.escape(file)) or first_line(text)
            problems = []
            if rc != 2:
                problems.append(f"swapctl exited {rc}, expected 2 (config error)")
            if file not in text:
                problems.append(f"its message does not name {file}")
            for w in words:
                if not re.search(w, text):
                    problems.append(f"its message does not say '{w}'")
            return rc, line, problems

        def row2_local():
            bad = f"{out}/pki-with-foreign-cert"
            copy_public(real, bad)
            for f in ["cert.pem", "key.pem"]:
                shutil.copy(f"{foreign}/identities/operator/{f}", f"{bad}/identities/operator/{f}")
            rc, line, problems = local_rejection("operator", bad, f"{bad}/identities/operator/cert.pem",
                                                 "unable to get local issuer certificate")
            expect(not problems, "; ".join(problems) + f": '{line}'")
            return f"exit {rc}: '{line}'"

        def row3():
            rc, line, problems = local_rejection("expired", real, f"{real}/identities/expired/cert.pem", "expired")
            # The same identity for a service, for comparison.
            svc_rc, svc_text = ctl("expired-supervisor", [b("swap_supervisor")], as_("expired"))
            svc_line = first_line(svc_text, "expired")
            if svc_rc != 2 or "expired" not in svc_text:
                problems.append(f"swap_supervisor with the same identity exited {svc_rc}: '{first_line(svc_text)}'")
            expect(not problems, "; ".join(problems) + f": swapctl said '{line}'")
            return f"swapctl exit {rc}: '{line}'; swap_supervisor exit {svc_rc}: '{svc_line}'"

        def row4():
            bad = f"{out}/pki-tampered"
            copy_public(real, bad)
            p7s = f"{bad}/identities/operator/permissions.p7s"
            data = bytearray(open(p7s, "rb").read())
            grant = data.index(b"<grant")
            topic = data.index(b"</topic>", grant) - 1  # the last letter of the first topic of the grant
            before = bytes(data[data.rindex(b"<topic>", 0, topic) + 7:topic + 1]).decode()
            data[topic] ^= 0x01
            after = bytes(data[data.rindex(b"<topic>", 0, topic) + 7:topic + 1]).decode()
            open(p7s, "wb").write(data)
            rc, line, problems = local_rejection("operator", bad, p7s, "signature")
            expect(not problems, "; ".join(problems) + f": '{line}'")
            return f"grant topic '{before}' -> '{after}': exit {rc}: '{line}'"

        def row10():
            # The same organisation's CAs, another site's domain: it authenticates, and its grant
            # names the other domain alone.
            site_b, other = f"{out}/pki-site-b", (group.domain + 1) % 233
            pki("init", site_b, "--ca-from", real, "--domain", other, "--table", TABLE)
            pki("issue", "operator", "--role", "operator", "--dir", site_b)
            rc, line, problems = local_rejection("operator", site_b, f"{site_b}/identities/operator/permissions.p7s",
                                                 rf"allows domain\(s\) {other}, not domain {group.domain}")
            # On its own site's domain the same identity is valid: it starts (and finds no mission there).
            own_rc, own_text = ctl("site-b-own-domain", [swapctl, "status", "--timeout", "2"],
                                   dict(as_("operator", site_b), SWAP_DOMAIN_ID=str(other)))
            if own_rc != 1 or "no mission status" not in own_text:
                problems.append(f"on its own domain {other} it exited {own_rc}: '{first_line(own_text)}'")
            expect(not problems, "; ".join(problems) + f": '{line}'")
            return f"exit {rc}: '{line}'; on its own domain {other}: exit {own_rc} (valid, no mission there)"

        row(2, "foreign CA (local)", row2_local)
        row(3, "expired certificate", row3)
        row(4, "tampered permissions", row4)
        row(10, "another site's domain", row10)

        for name, p in procs.items():
            group.wait_for_output(p, "ready", timeout=60)
        print(f"robot side ready after {time.monotonic() - t0:.1f} s", flush=True)

        def secure_read(label, identity):
            """An authorised `swapctl status` as `identity` (swapctl itself tries a new participant
            when the secure discovery race leaves its first one hearing nothing)."""
            return ctl(label, [swapctl, "status", "--timeout", "30"], as_(identity))

        def status(label):
            """Mode and output of an authorised status read (the operator). A new secure participant
            authenticates with every service first; on a loaded 2-core machine, and right after a
            participant failed authentication (row 2), Fast DDS 2.9.1 took more than 10 s for that
            (CI), so the read may take 30."""
            rc, text = secure_read(f"status-{label}", "operator")
            m = re.search(r"^mode\s+(\S+)", text, re.M)
            if rc != 0 or not m:
                raise TestFailure(f"authorised swapctl status failed (exit {rc}): {first_line(text)}")
            return m.group(1), text

        def command(kind, env, timeout=30):  # 30: see status()
            return ctl(f"{kind}-{env.get('SWAP_IDENTITY', 'none')}-{env['SWAP_SECURITY']}",
                       [swapctl, kind, "--timeout", str(timeout)], env)

        log_of = lambda: supervisor.output()
        issued = {}  # command kind -> identity printed by swapctl

        def accepted(kind, transient=(), patience=30):
            deadline = time.monotonic() + patience
            attempts = 0
            while True:  # only while the mission is not ready for the command (transient answers)
                attempts += 1
                rc, text = command(kind, as_("operator"))
                if rc == 0 or not any(t in text for t in transient) or time.monotonic() > deadline:
                    break
                time.sleep(1)
            expect(rc == 0, f"swapctl {kind} as operator exited {rc}: {first_line(text, 'swapctl') or text}")
            m = re.search(r"^accepted \(as (.*)\)$", text, re.M)
            expect(m, f"swapctl {kind} printed no 'accepted (as ...)': {text}")
            expect(subject(m.group(1)) == OPERATOR,
                   f"swapctl {kind} accepted as '{m.group(1)}', not the operator's certificate subject")
            issued[kind] = m.group(1)
            return attempts

        state = {}

        def row6_start():
            transient = ["heartbeat not alive", "no robot position yet"]
            # A service the supervisor never hears heals itself (dds/peer_watch.hpp): 15 s, then 30.
            attempts = accepted("start", transient, patience=60)
            mode, _ = status("after-start")
            expect(mode in ("exploration", "hole_coverage", "inspection"), f"mode after start is {mode}")
            state["running_mode"] = mode
            accepted("pause")
            mode, _ = status("after-pause")
            expect(mode == "paused", f"mode after pause is {mode}, expected paused")
            return (f"start exit 0 ({attempts} attempt{'s' if attempts > 1 else ''}) -> {state['running_mode']}, "
                    f"pause exit 0 -> paused, 'accepted (as {issued['start']})'")

        def unchanged(after_what, log_before):
            mode, _ = status(after_what)
            new_log = log_of()[len(log_before):]
            expect(mode == "paused", f"mode changed to {mode} (expected still paused)")
            for bad in ["command abort", "aborted"]:
                expect(bad not in new_log, f"the supervisor logged '{first_line(new_log, bad)}'")
            return mode

        def row1():
            log_before = log_of()
            off = {"SWAP_SECURITY": "off"}
            t = str(args.deny_timeout)
            jobs = [ctl.run("insecure-status", [swapctl, "status", "--timeout", t], off),
                    ctl.run("insecure-abort", [swapctl, "abort", "--timeout", t], off),
                    ctl.run("insecure-export", [swapctl, "export", f"{out}/insecure-export", "--timeout", t], off)]
            (s_rc, s_text), (a_rc, a_text), (e_rc, e_text) = [ctl.wait(j) for j in jobs]
            problems = []
            if s_rc != 1 or "no mission status" not in s_text:
                problems.append(f"status exited {s_rc}: {first_line(s_text)}")
            if a_rc != 1:
                problems.append(f"abort exited {a_rc}: {first_line(a_text)}")
            written = [f for _, _, fs in os.walk(f"{out}/insecure-export") for f in fs]
            if e_rc != 1 or written:
                problems.append(f"export (a reader of mesh, map, status, metrics, health) exited {e_rc}, "
                                f"wrote {written}")
            expect(not problems, "; ".join(problems))
            mode = unchanged("after-insecure", log_before)
            return (f"status exit 1 ('{first_line(s_text, 'swapctl')}'), abort exit 1 ('{first_line(a_text, 'swapctl')}'), "
                    f"insecure export exit 1 with nothing written; mode still {mode}, no abort in the supervisor log")

        def remote_rejection(identity, pki_dir, rejected):
            """`identity`'s abort, from pki_dir: no effect, and the robot side logs `rejected`."""
            log_before = log_of()
            logs_before = {n: len(p.output()) for n, p in procs.items()}
            rc, text = command("abort", as_(identity, pki_dir), args.deny_timeout)
            problems = []
            if rc == 0:
                problems.append(f"the abort of {identity} from {pki_dir} exited 0: {text}")
            # The robot side's reason for ignoring it (a warning, logged once per 30 s per process).
            seen = {}
            deadline = time.monotonic() + 5
            while not seen and time.monotonic() < deadline:
                for n, p in procs.items():
                    line = first_line(p.output()[logs_before[n]:], rejected)
                    if line:
                        seen[n] = line
                time.sleep(0.2)
            if not seen:
                problems.append(f"no robot service logged '{rejected}'")
            expect(not problems, "; ".join(problems))
            mode = unchanged(f"after-{identity}", log_before)
            own = first_line(text, rejected)
            example = seen.get("supervisor") or next(iter(seen.values()))
            return (f"abort exit {rc} ('{first_line(text, 'swapctl:')}'); mode still {mode}; logged by "
                    f"{', '.join(sorted(seen))}: '{example[example.find('fastdds'):]}'"
                    + (f"; that swapctl itself: '{own[own.find('fastdds'):]}'" if own else ""))

        def row2_remote():
            return remote_rejection("operator", foreign,
                                    r"Invalidation error of certificate\s+\(unable to get local issuer certificate\)")

        def row8():
            return remote_rejection("stolen", stale, r"Invalidation error of certificate\s+\(certificate revoked\)")

        def row9():
            ports = {}
            for label, proc in grounds.items():
                group.wait_for_output(proc, "listening on http://", timeout=60)
                # The last one: a self-heal re-executes swap_ground, and port 0 is a new port each time.
                ports[label] = int(re.findall(r"listening on http://[\d.]+:(\d+)/", proc.output())[-1])
            state = ground_json(ports["ground"], "/api/state")
            expect(state and state.get("planned_path"), "the ground identity's page shows no planned path")
            expect(state.get("meshes"), "the ground identity's page shows no mesh")
            denied_code, denied = ground_command(ports["ground"], "pause")
            expect(denied_code == 403 and "may not send mission commands" in str(denied),
                   f"the ground identity's command answered {denied_code}: {denied}")
            code, reply = ground_command(ports["ground-operator"], "pause")
            expect(code == 200 and subject(reply.get("issuer", "")) == OPERATOR,
                   f"the page's command with operator_identity answered {code}: {reply}")
            return (f"planned path of {len(state['planned_path']['points'])} points, {len(state['meshes'])} meshes; "
                    f"commands as ground: {denied_code} {denied}; with operator_identity: "
                    f"200, {'accepted' if reply.get('accepted') else 'rejected: ' + reply.get('reason', '')} "
                    f"(as {reply.get('issuer')})")

        def row5():
            log_before = log_of()
            s_rc, s_text = secure_read("viewer-status", "viewer")
            expect(s_rc == 0 and re.search(r"^mode\s+paused", s_text, re.M),
                   f"viewer's status read (it may subscribe) exited {s_rc}: {first_line(s_text)}")
            rc, text = command("abort", as_("viewer"), args.deny_timeout)
            expect(rc == 1, f"viewer's abort exited {rc}, expected 1: {first_line(text, 'swapctl')}")
            expect("may not send mission commands" in text,
                   f"viewer's abort did not say 'may not send mission commands': {first_line(text, 'swapctl')}")
            mode = unchanged("after-viewer", log_before)
            return (f"viewer status exit 0 (mode paused: authenticated, may read); abort exit 1: "
                    f"'{first_line(text, 'may not send')}'; mode still {mode}")

        def row6_rest():
            accepted("resume")
            mode, _ = status("after-resume")
            expect(mode in ("exploration", "hole_coverage", "inspection"),
                   f"mode after resume is {mode}, expected {state['running_mode']} (as before the pause)")
            accepted("home")
            home_mode, _ = status("after-home")
            expect(home_mode in ("return_home", "done"), f"mode after home is {home_mode}")
            group.wait_for_output(supervisor, "mission done", timeout=120)
            final, _ = status("final")
            expect(final == "done", f"final mode {final}")
            log = log_of()
            lines = {}
            for kind in ["start", "pause", "resume", "return_home"]:
                m = re.search(rf"command {kind} from (\S+) \((swapctl@[^)]*)\)", log)
                expect(m, f"the supervisor logged no 'command {kind} from ...'")
                expect(subject(m.group(1)) == OPERATOR,
                       f"the supervisor logged 'command {kind} from {m.group(1)}', not the operator's subject")
                expect(m.group(2) == f"swapctl@{HOST}", f"issuer {m.group(2)} != swapctl@{HOST}")
                lines[kind] = m.group(0)
            return (f"resume exit 0 -> {mode}, home exit 0 -> {home_mode} -> {final}; supervisor: "
                    f"'{lines['start']}' (and pause, resume, return_home likewise)")

        started_ok = len(rows)
        row(6, "authorised operator: start, pause", row6_start)
        if not rows[started_ok][2]:
            raise TestFailure("the mission could not be started and paused: rows 1, 2, 5 need it")
        row(1, "no certificate", row1)
        row(2, "foreign CA (remote)", row2_remote)
        row(8, "revoked certificate", row8)
        row(5, "no write permission", row5)
        row(6, "authorised operator: resume, home", row6_rest)
        row(9, "ground station", row9)  # after the flight: the planned paths went by
        if not all(r[2] for r in rows):
            group.failed = True


# ---------------------------------------------------------------- row 7

CAPTURE = r'''
import signal, socket, struct, sys, time
ifname, path = sys.argv[1], sys.argv[2]
s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(0x0003))  # ETH_P_ALL, both directions
s.bind((ifname, 0))
s.settimeout(0.1)
stop = []
signal.signal(signal.SIGTERM, lambda *a: stop.append(1))
frames = size = 0
with open(path, "wb") as f:
    f.write(struct.pack("<IHHiIII", 0xa1b2c3d4, 2, 4, 0, 0, 262144, 1))  # pcap, Ethernet
    print(f"capturing on {ifname}", flush=True)
    while not stop:
        try:
            data = s.recv(262144)
        except socket.timeout:
            continue
        t = time.time()
        f.write(struct.pack("<IIII", int(t), int(t % 1 * 1e6), len(data), len(data)) + data)
        frames += 1
        size += len(data)
print(f"captured {frames} frames, {size} bytes", flush=True)
'''


def capture():
    hosts = TwoHosts("swapc", net=214)
    robot, ground = hosts.robot, hosts.ground
    ground_ns, ground_if = hosts.ground_ns, hosts.ground_if
    with hosts:
        results = {}
        pki_dir = None
        for security in ["off", "on"]:
            with ProcessGroup(f"security_capture_{security}", env={"SWAP_SECURITY": security}) as group:
                for var in ["SWAP_IDENTITY", "SWAP_CLOCK", "SWAP_DDS_PARTICIPANT", "SWAP_DDS_PEERS"]:
                    group.env.pop(var, None)
                if pki_dir is None:
                    pki_dir = f"{group.dir}/pki"
                    make_pki(pki_dir, [("mapping", "robot"), ("supervisor", "robot"), ("operator", "operator")])
                group.env["SWAP_PKI_DIR"] = pki_dir
                try:
                    results[security] = capture_once(group, robot, ground, ground_ns, ground_if, security)
                except TestFailure:
                    group.failed = True
                    raise
        off, on_ = results["off"], results["on"]
        return (f"veth {ground_if} in {ground_ns}: security off {off['frames']} frames / {off['bytes']} B, "
                f"found {off['found']}; security on {on_['frames']} frames / {on_['bytes']} B with the same "
                f"payloads delivered, found none of them (clear as documented: {on_['clear']})")


def capture_once(group, robot, ground, ground_ns, ground_if, security):
    out = group.dir
    services = [group.start("supervisor", robot([b("swap_supervisor")])),
                group.start("mapping", robot([b("swap_mapping"), "--world", args.world, "--state-dir",
                                              f"{out}/mapping"]))]
    for p in services:
        group.wait_for_output(p, "ready", timeout=60)
    script = f"{out}/capture.py"
    open(script, "w").write(CAPTURE)
    pcap = f"{out}/ground.pcap"
    cap = group.start("capture", ["ip", "netns", "exec", ground_ns, sys.executable, script, ground_if, pcap])
    group.wait_for_output(cap, "capturing", timeout=10)
    ctl = Runner(group)
    env = {"SWAP_IDENTITY": "operator"}
    # Payloads that cross the link: heartbeats and the mission status to the ground, a mission
    # command to the robot (rejected: no simulator, but answered, so it arrived).
    deadline = time.monotonic() + 30
    while True:
        rc, status = ctl("status", ground([b("swapctl"), "status", "--timeout", "30"]), env)
        mapping_line = first_line(status, r"^service swap_mapping .*semantic points")
        if (rc == 0 and mapping_line) or time.monotonic() > deadline:
            break
    expect(rc == 0 and mapping_line,
           f"security {security}: the ground's swapctl status did not get the robot's status and mapping's "
           f"heartbeat (exit {rc}): {status}")
    c_rc, command = ctl("start", ground([b("swapctl"), "start", "--timeout", "10"]), env)
    reason = re.search(r"command rejected: (.*)$", command, re.M)
    expect(c_rc == 1 and reason, f"security {security}: swapctl start was not answered with a rejection "
                                 f"(exit {c_rc}): {command}")
    time.sleep(args.capture_seconds)  # more heartbeats and statuses
    group.kill(cap, signal.SIGTERM)
    data = open(pcap, "rb").read()
    frames = first_line(cap.output(), "captured")
    m = re.search(r"captured (\d+) frames, (\d+) bytes", frames)
    expect(m and int(m.group(1)) > 10, f"security {security}: the capture saw almost nothing: {cap.output()}")
    markers = {
        f"swapctl@{HOST}": "MissionCommand.issuer, ground -> robot",
        reason.group(1).strip(): "MissionStatus.last_command.reason, robot -> ground",
        "semantic points sent": "mapping's Heartbeat.status, robot -> ground",
    }
    found = {k: data.count(k.encode()) for k in markers}
    print(f"security {security}: {m.group(1)} frames, {m.group(2)} B on {ground_if}; delivered: "
          f"'{mapping_line}', '{reason.group(1)}'; markers in the capture: {found}", flush=True)
    result = {"frames": int(m.group(1)), "bytes": int(m.group(2)),
              "found": {k: v for k, v in found.items() if v}}
    if security == "off":
        missing = [f"'{k}' ({markers[k]})" for k, v in found.items() if not v]
        expect(not missing, f"control with security off: the capture misses {', '.join(missing)}: the capture "
                            f"is broken (or the traffic did not go over UDP on {ground_if}), so the secure run "
                            f"would prove nothing")
    else:
        leaked = [f"'{k}' ({markers[k]}) {v}x" for k, v in found.items() if v]
        expect(not leaked, f"security on: plaintext payload on the wire: {', '.join(leaked)}")
        # Sanity: the secure traffic was captured (participant names are sent in clear, by design).
        clear = {k: data.count(k.encode()) for k in ["swap_supervisor", "swapctl"]}
        expect(all(clear.values()), f"security on: the capture holds no discovery of the participants: {clear}")
        result["clear"] = ", ".join(f"participant name '{k}' {v}x" for k, v in clear.items())
    return result


def test():
    t0 = time.monotonic()
    if args.part in ("all", "matrix"):
        matrix()
    if args.part in ("all", "capture"):
        row(7, "passive capture", capture)
    print(f"wall time {time.monotonic() - t0:.1f} s", flush=True)
    failed = [f"row {n} {name}" for n, name, ok, _ in rows if not ok]
    if failed:
        raise TestFailure(f"{len(failed)} of {len(rows)} rows failed: {', '.join(failed)}")


run(test)
