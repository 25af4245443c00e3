#!/usr/bin/env python3
"""Unit test of tools/pki/swap_pki.py: runs init/issue/revoke into temporary directories and checks
the result with the openssl command (chains, CRL, S/MIME signatures, expiry) and against the access
table and the domains given to init.

    python3 tools/pki/test_swap_pki.py      (or: python3 -m unittest discover -s tools/pki)
"""

import datetime as dt
import json
import os
import re
import shutil
import stat
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
TOOL = HERE / "swap_pki.py"
TABLE = ROOT / "config" / "security" / "access.yaml"
TOPICS_HPP = ROOT / "common" / "dds" / "topics.hpp"

sys.path.insert(0, str(HERE))
import swap_pki  # noqa: E402

# name -> role of every identity the test issues (expired is issued already expired).
IDENTITIES = {
    "sim": "robot", "mapping": "robot", "planner": "robot", "supervisor": "robot",
    "meshing": "ground", "ground": "ground", "viewer": "ground",
    "operator": "operator", "alice": "operator",
}


def run(*args, check=True):
    r = subprocess.run([sys.executable, str(TOOL), *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"swap_pki {' '.join(map(str, args))} failed ({r.returncode}): {r.stderr}")
    return r


def openssl(*args):
    return subprocess.run(["openssl", *map(str, args)], capture_output=True, text=True)


def crl_verify(dir_, cert):
    """openssl verify with CRL checking, as Fast DDS checks a certificate given identity_crl."""
    return openssl("verify", "-crl_check", "-CRLfile", dir_ / "identity_crl.pem", "-CAfile", dir_ / "identity_ca.pem",
                   cert)


class UsageErrors:
    def assertUsageError(self, args, fragment):
        r = run(*args, check=False)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        self.assertIn(fragment, r.stderr)


class SwapPkiTest(UsageErrors, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="swap_pki_test_"))
        cls.dir = cls.tmp / "pki"
        run("init", cls.dir, "--days", "30")
        for name, role in IDENTITIES.items():
            run("issue", name, "--role", role, "--dir", cls.dir, "--days", "2")
        run("issue", "expired", "--role", "ground", "--dir", cls.dir,
            "--not-before", "2020-01-01T00:00:00Z", "--not-after", "2021-01-01T00:00:00Z")
        cls.table = swap_pki.AccessTable(TABLE)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def ident(self, name, f=""):
        return self.dir / "identities" / name / f

    def smime_content(self, p7s):
        r = openssl("smime", "-verify", "-text", "-in", p7s, "-CAfile", self.dir / "permissions_ca.pem")
        self.assertEqual(r.returncode, 0, f"{p7s}: {r.stderr}")
        return r.stdout

    def grant(self, name):
        root = ET.fromstring(self.smime_content(self.ident(name, "permissions.p7s")))
        grants = root.findall("permissions/grant")
        self.assertEqual(len(grants), 1)
        g = grants[0]
        return {
            "subject": g.findtext("subject_name"),
            "publish": {t.text for t in g.findall("allow_rule/publish/topics/topic")},
            "subscribe": {t.text for t in g.findall("allow_rule/subscribe/topics/topic")},
            "default": g.findtext("default"),
            "domains": (g.findtext("allow_rule/domains/id_range/min"), g.findtext("allow_rule/domains/id_range/max")),
            "deny_rules": g.findall("deny_rule"),
        }

    # ---- layout and keys ----

    def test_layout(self):
        for f in ("identity_ca.pem", "identity_ca.key", "permissions_ca.pem", "permissions_ca.key",
                  "governance.xml", "governance.p7s", "access.yaml", "identity_crl.pem", "serials.json"):
            self.assertTrue((self.dir / f).is_file(), f)
        for name in list(IDENTITIES) + ["expired"]:
            self.assertEqual(sorted(os.listdir(self.ident(name))),
                             ["cert.pem", "key.pem", "permissions.p7s", "permissions.xml"], name)
        self.assertEqual((self.dir / "access.yaml").read_text(), TABLE.read_text())

    def test_modes(self):
        self.assertEqual(stat.S_IMODE(self.dir.stat().st_mode), 0o700)
        for key in [self.dir / "identity_ca.key", self.dir / "permissions_ca.key"] + \
                [self.ident(n, "key.pem") for n in IDENTITIES]:
            self.assertEqual(stat.S_IMODE(key.stat().st_mode), 0o600, key)

    def test_keys_are_p256(self):
        for key in (self.dir / "identity_ca.key", self.dir / "permissions_ca.key", self.ident("sim", "key.pem")):
            text = openssl("pkey", "-in", key, "-noout", "-text").stdout
            self.assertIn("prime256v1", text, key)
        text = openssl("x509", "-in", self.ident("sim", "cert.pem"), "-noout", "-text").stdout
        self.assertIn("ecdsa-with-SHA256", text)  # Fast DDS accepts only ECDSA-SHA256 / RSA-SHA256

    def test_two_separate_cas(self):
        a = openssl("x509", "-in", self.dir / "identity_ca.pem", "-noout", "-subject", "-fingerprint").stdout
        b = openssl("x509", "-in", self.dir / "permissions_ca.pem", "-noout", "-subject", "-fingerprint").stdout
        self.assertNotEqual(a, b)

    # ---- certificates ----

    def test_certificates_chain_to_identity_ca(self):
        for name in IDENTITIES:
            r = openssl("verify", "-CAfile", self.dir / "identity_ca.pem", self.ident(name, "cert.pem"))
            self.assertEqual(r.returncode, 0, f"{name}: {r.stdout}{r.stderr}")
            r = openssl("verify", "-CAfile", self.dir / "permissions_ca.pem", self.ident(name, "cert.pem"))
            self.assertNotEqual(r.returncode, 0, f"{name} must not chain to the permissions CA")

    def test_expired_certificate_is_reported_expired(self):
        r = openssl("verify", "-CAfile", self.dir / "identity_ca.pem", self.ident("expired", "cert.pem"))
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("certificate has expired", r.stdout + r.stderr)
        r = run("verify", self.dir, "expired", check=False)
        self.assertEqual(r.returncode, 1)
        self.assertIn("certificate has expired", r.stdout)
        self.assertIn("2021-01-01T00:00:00", self.ident("expired", "permissions.xml").read_text())

    def test_subject_matches_permissions(self):
        for name, role in IDENTITIES.items():
            subject = openssl("x509", "-in", self.ident(name, "cert.pem"), "-noout", "-subject",
                              "-nameopt", "RFC2253").stdout.strip()
            self.assertEqual(subject, f"subject=CN={name},OU={role},O=swap")
            self.assertEqual(self.grant(name)["subject"], f"CN={name},OU={role},O=swap")

    def test_key_matches_certificate(self):
        for name in IDENTITIES:
            a = openssl("pkey", "-in", self.ident(name, "key.pem"), "-pubout").stdout
            b = openssl("x509", "-in", self.ident(name, "cert.pem"), "-noout", "-pubkey").stdout
            self.assertEqual(a, b, name)

    def test_default_validity_is_days(self):
        end = openssl("x509", "-in", self.ident("sim", "cert.pem"), "-noout", "-checkend", str(2 * 86400 - 600))
        self.assertEqual(end.returncode, 0)
        end = openssl("x509", "-in", self.ident("sim", "cert.pem"), "-noout", "-checkend", str(2 * 86400 + 600))
        self.assertNotEqual(end.returncode, 0)

    # ---- signed documents ----

    def test_governance_signed_by_permissions_ca(self):
        self.assertEqual(self.smime_content(self.dir / "governance.p7s").replace("\r\n", "\n"),
                         (self.dir / "governance.xml").read_text())
        r = openssl("smime", "-verify", "-text", "-in", self.dir / "governance.p7s",
                    "-CAfile", self.dir / "identity_ca.pem")
        self.assertNotEqual(r.returncode, 0, "must not verify against the identity CA")

    def test_permissions_signed_by_permissions_ca(self):
        for name in IDENTITIES:
            self.assertEqual(self.smime_content(self.ident(name, "permissions.p7s")).replace("\r\n", "\n"),
                             self.ident(name, "permissions.xml").read_text())

    def test_tampered_permissions_do_not_verify(self):
        text = self.ident("mapping", "permissions.p7s").read_text()
        self.assertIn("<topic>swap/map/update</topic>", text)
        bad = self.tmp / "tampered.p7s"
        bad.write_text(text.replace("<topic>swap/map/update</topic>", "<topic>swap/vehicle/command</topic>", 1))
        r = openssl("smime", "-verify", "-text", "-in", bad, "-CAfile", self.dir / "permissions_ca.pem")
        self.assertNotEqual(r.returncode, 0)

    def test_governance_content(self):
        root = ET.fromstring(self.smime_content(self.dir / "governance.p7s"))
        rules = root.findall("domain_access_rules/domain_rule")
        self.assertEqual(len(rules), 1)
        r = rules[0]
        self.assertEqual((r.findtext("domains/id_range/min"), r.findtext("domains/id_range/max")), ("0", "232"))
        self.assertEqual(r.findtext("allow_unauthenticated_participants"), "false")
        self.assertEqual(r.findtext("enable_join_access_control"), "true")
        self.assertEqual(r.findtext("discovery_protection_kind"), "ENCRYPT")
        self.assertEqual(r.findtext("liveliness_protection_kind"), "ENCRYPT")
        self.assertIn(r.findtext("rtps_protection_kind"), ("SIGN", "ENCRYPT"))
        topic_rules = r.findall("topic_access_rules/topic_rule")
        self.assertEqual(len(topic_rules), 1)
        t = topic_rules[0]
        self.assertEqual(t.findtext("topic_expression"), "*")
        for flag in ("enable_discovery_protection", "enable_liveliness_protection",
                     "enable_read_access_control", "enable_write_access_control"):
            self.assertEqual(t.findtext(flag), "true", flag)
        self.assertEqual(t.findtext("metadata_protection_kind"), "ENCRYPT")
        self.assertEqual(t.findtext("data_protection_kind"), "ENCRYPT")

    # ---- permissions follow the table ----

    def test_permissions_follow_the_table(self):
        for name, role in IDENTITIES.items():
            g = self.grant(name)
            self.assertEqual(g["default"], "DENY", name)
            self.assertEqual(g["deny_rules"], [], name)
            self.assertEqual(g["domains"], ("0", "232"), name)
            for topic, rule in self.table.topics.items():
                def applies(who):
                    return any(w in ("everyone", name, f"{role}/*") for w in who)
                self.assertEqual(topic in g["publish"], applies(rule["publish"]), f"{name} publish {topic}")
                self.assertEqual(topic in g["subscribe"], applies(rule["subscribe"]), f"{name} subscribe {topic}")
            self.assertTrue(g["publish"] | g["subscribe"] <= set(self.table.topics), name)

    def test_the_rules_that_matter(self):
        writers = {t: {n for n in IDENTITIES if t in self.grant(n)["publish"]} for t in self.table.topics}
        self.assertEqual(writers["swap/vehicle/command"], {"supervisor"})
        self.assertEqual(writers["swap/mission/command"], {"operator", "alice"})
        # only swap's services beat: an observer or an operator cannot fake a heartbeat
        self.assertEqual(writers["swap/health"], {"sim", "mapping", "planner", "supervisor", "meshing", "ground"})
        # every service that beats hears the others (self-healing discovery, dds/peer_watch.hpp)
        readers = {n for n in IDENTITIES if "swap/health" in self.grant(n)["subscribe"]}
        self.assertLessEqual(writers["swap/health"], readers)
        self.assertEqual(writers["swap/sim/clock"], {"sim"})
        self.assertEqual(writers["swap/semantic/points"], {"mapping"})
        self.assertEqual(self.grant("ground")["publish"], {"swap/health"})
        self.assertEqual(self.grant("viewer")["publish"], set())  # an observer publishes nothing
        self.assertEqual(self.grant("viewer")["subscribe"], self.grant("ground")["subscribe"])
        self.assertIn("swap/semantic/points", self.grant("meshing")["subscribe"])
        readers = {n for n in IDENTITIES if "swap/sensor/cloud" in self.grant(n)["subscribe"]}
        self.assertEqual(readers, {"mapping"})  # the full clouds never cross the robot -> ground link
        for t in ("swap/map/snapshot", "swap/semantic/mesh", "swap/mission/status", "swap/health",
                  "swap/eval/metrics"):  # swapctl status / watch / export
            self.assertIn(t, self.grant("alice")["subscribe"], t)

    def test_every_topic_of_topics_hpp_is_in_the_table(self):
        names = set(re.findall(r'> k\w+\{"([^"]+)"', TOPICS_HPP.read_text()))
        self.assertTrue(names)
        self.assertEqual(names - set(self.table.topics), set())

    def test_verify_prints_rights(self):
        r = run("verify", self.dir, "supervisor")
        self.assertIn("certificate: ok", r.stdout)
        self.assertIn("swap/vehicle/command", r.stdout.split("publish:")[1].split("\n")[0])
        self.assertNotIn("PROBLEM", r.stdout)

    def test_export_leaves_ca_keys_behind(self):
        out = self.tmp / "robot"
        run("export", self.dir, out, "sim", "mapping")
        self.assertFalse((out / "identity_ca.key").exists())
        self.assertFalse((out / "permissions_ca.key").exists())
        self.assertEqual(sorted(os.listdir(out / "identities")), ["mapping", "sim"])
        self.assertFalse((out / "serials.json").exists())
        self.assertEqual((out / "identity_crl.pem").read_text(), (self.dir / "identity_crl.pem").read_text())
        self.assertEqual(run("verify", out, "sim").returncode, 0)

    def test_export_for_the_services_group_keeps_keys_owner_only(self):
        import grp
        group = grp.getgrgid(os.getgid()).gr_name  # the test's own: no need for a `swap` group
        out = self.tmp / "robot-group"
        run("export", self.dir, out, "mapping", "--group", group)
        ident = out / "identities" / "mapping"
        self.assertEqual(stat.S_IMODE(ident.stat().st_mode), 0o750)
        self.assertEqual(stat.S_IMODE((ident / "cert.pem").stat().st_mode), 0o644)
        self.assertEqual(stat.S_IMODE((ident / "permissions.p7s").stat().st_mode), 0o644)
        # each unit gets its own key as a systemd credential: the group never reads one
        self.assertEqual(stat.S_IMODE((ident / "key.pem").stat().st_mode), 0o600)

    # ---- errors: exit 2, one line ----

    def test_errors(self):
        d = self.dir
        self.assertUsageError(["issue", "x", "--role", "pilot", "--dir", d], "unknown role 'pilot'")
        self.assertUsageError(["issue", "bob", "--role", "robot", "--dir", d], "not allowed for role robot")
        self.assertUsageError(["issue", "supervisor", "--role", "operator", "--dir", d], "reserved for role robot")
        self.assertUsageError(["issue", "meshing", "--role", "robot", "--dir", d], "reserved for role ground")
        self.assertUsageError(["issue", "x", "--role", "robot", "--dir", self.tmp / "missing"], "does not exist")
        self.assertUsageError(["issue", "sim", "--role", "robot", "--dir", d], "already exists")
        self.assertUsageError(["issue", "a,b", "--role", "operator", "--dir", d], "invalid identity name")
        self.assertUsageError(["issue", "../x", "--role", "operator", "--dir", d], "invalid identity name")
        self.assertUsageError(["issue", "x", "--role", "operator", "--dir", d, "--not-before", "soon"], "ISO")
        self.assertUsageError(["issue", "x", "--role", "operator", "--dir", d,
                               "--not-before", "2024-02-01", "--not-after", "2024-01-01"], "later than")
        self.assertUsageError(["init", d], "already holds a PKI")
        self.assertUsageError(["verify", d, "nobody"], "nobody")
        self.assertUsageError(["issue", "x"], "--role")
        self.assertUsageError(["init", self.tmp / "pki_bad_domain", "--domain", "233"], "not a domain id")
        self.assertFalse((self.tmp / "pki_bad_domain").exists())
        self.assertUsageError([], "command")
        self.assertFalse(any(p.name.startswith(".") for p in (d / "identities").iterdir()), "no scratch left")

    def test_bad_tables(self):
        cases = {
            "topics:\n  a/b:\n    publish: [sim]\n": "key 'roles'",
            "roles: {}\n": "unsupported value",
            "roles:\n  robot: [sim]\ntopics:\n  a/b:\n    publish: [nobody]\n": "no name listed under roles",
            "roles:\n  robot: [sim]\ntopics:\n  a/b:\n    publish: [pilot/*]\n": "unknown role",
            "roles:\n  robot: [sim]\n  ground: [sim]\ntopics:\n  a/b:\n    publish: [sim]\n": "both",
            "roles:\n  robot: [sim]\ntopics:\n  a/b:\n    publish: [sim]\n    write: [sim]\n": "unknown key 'write'",
            "roles:\n  robot: [sim]\ntopics:\n  a/b:\n    publish:\n      - sim\n": "block lists",
        }
        for i, (text, fragment) in enumerate(cases.items()):
            f = self.tmp / f"bad{i}.yaml"
            f.write_text(text)
            self.assertUsageError(["init", self.tmp / f"pki_bad{i}", "--table", f], fragment)
            self.assertFalse((self.tmp / f"pki_bad{i}").exists())

    def test_table_reader_agrees_with_pyyaml(self):
        try:
            import yaml
        except ImportError:
            self.skipTest("PyYAML not installed")
        self.assertEqual(swap_pki.parse_yaml_subset(TABLE.read_text(), "access.yaml"), yaml.safe_load(TABLE.read_text()))


class RevocationTest(UsageErrors, unittest.TestCase):
    """revoke, issue --force and crl against `openssl verify -crl_check`, in a PKI of their own."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="swap_pki_test_"))
        cls.dir = cls.tmp / "pki"
        run("init", cls.dir, "--days", "30")
        cls.initial_crl = (cls.dir / "identity_crl.pem").read_text()
        for name, role in (("mapping", "robot"), ("planner", "robot"), ("alice", "operator"), ("bob", "operator")):
            run("issue", name, "--role", role, "--dir", cls.dir, "--days", "2")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def cert(self, name):
        return self.dir / "identities" / name / "cert.pem"

    def serial(self, cert):
        return openssl("x509", "-in", cert, "-noout", "-serial").stdout.strip().split("=")[1]

    def crl_text(self):
        return openssl("crl", "-in", self.dir / "identity_crl.pem", "-noout", "-text").stdout

    def test_init_writes_an_empty_crl_signed_by_the_identity_ca(self):
        crl = self.tmp / "initial_crl.pem"
        crl.write_text(self.initial_crl)
        r = openssl("crl", "-in", crl, "-noout", "-CAfile", self.dir / "identity_ca.pem")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("verify OK", r.stdout + r.stderr)
        r = openssl("crl", "-in", crl, "-noout", "-CAfile", self.dir / "permissions_ca.pem")
        self.assertNotIn("verify OK", r.stdout + r.stderr)
        self.assertIn("No Revoked Certificates", openssl("crl", "-in", crl, "-noout", "-text").stdout)

    def test_crl_lasts_as_long_as_the_identity_ca(self):
        def date(args, key):
            text = openssl(*args).stdout.strip().split(key + "=")[1]
            return dt.datetime.strptime(text, "%b %d %H:%M:%S %Y %Z")
        next_update = date(["crl", "-in", self.dir / "identity_crl.pem", "-noout", "-nextupdate"], "nextUpdate")
        ca_end = date(["x509", "-in", self.dir / "identity_ca.pem", "-noout", "-enddate"], "notAfter")
        self.assertLessEqual(abs((ca_end - next_update).total_seconds()), 3600)
        last_update = date(["crl", "-in", self.dir / "identity_crl.pem", "-noout", "-lastupdate"], "lastUpdate")
        now = dt.datetime.now(dt.timezone.utc).replace(tzinfo=None)
        self.assertLess(last_update, now - dt.timedelta(minutes=30))  # a host's clock may lag

    def test_revoke(self):
        self.assertEqual(crl_verify(self.dir, self.cert("alice")).returncode, 0)
        r = run("revoke", "alice", "--dir", self.dir, "--reason", "keyCompromise")
        self.assertIn("revoked alice", r.stdout)
        r = crl_verify(self.dir, self.cert("alice"))
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("certificate revoked", r.stdout + r.stderr)
        r = run("verify", self.dir, "alice", check=False)
        self.assertEqual(r.returncode, 1)
        self.assertIn("certificate: certificate revoked (keyCompromise", r.stdout)
        text = self.crl_text()
        self.assertIn(self.serial(self.cert("alice")), text)
        self.assertIn("Key Compromise", text)
        # the others, and an identity issued after the revocation, still verify with the CRL
        run("issue", "carol", "--role", "operator", "--dir", self.dir, "--days", "2")
        for name in ("mapping", "carol"):
            r = crl_verify(self.dir, self.cert(name))
            self.assertEqual(r.returncode, 0, f"{name}: {r.stdout}{r.stderr}")
            self.assertEqual(run("verify", self.dir, name).returncode, 0, name)
        self.assertUsageError(["revoke", "alice", "--dir", self.dir], "already revoked")
        entry = [e for e in self.record()["certificates"] if e["name"] == "alice"]
        self.assertEqual([(e["status"], e["reason"]) for e in entry], [("revoked", "keyCompromise")])

    def test_issue_force_revokes_the_replaced_certificate(self):
        old = self.tmp / "planner_old.pem"
        shutil.copyfile(self.cert("planner"), old)
        r = run("issue", "planner", "--role", "robot", "--dir", self.dir, "--days", "2", "--force")
        self.assertIn("superseded", r.stdout)
        r = crl_verify(self.dir, old)
        self.assertNotEqual(r.returncode, 0, "the replaced certificate must no longer be valid")
        self.assertIn("certificate revoked", r.stdout + r.stderr)
        self.assertIn("Superseded", self.crl_text())
        self.assertEqual(crl_verify(self.dir, self.cert("planner")).returncode, 0)
        self.assertEqual(run("verify", self.dir, "planner").returncode, 0)

    def test_revoke_errors(self):
        d = self.dir
        self.assertUsageError(["revoke", "nobody", "--dir", d], "unknown identity 'nobody'")
        self.assertUsageError(["revoke", "../x", "--dir", d], "invalid identity name")
        self.assertUsageError(["revoke", "bob", "--dir", d, "--reason", "lost"], "invalid choice")
        self.assertUsageError(["revoke", "bob", "--dir", self.tmp / "missing"], "does not exist")
        self.assertUsageError(["revoke", "--dir", d], "NAME")
        run("revoke", "bob", "--dir", d, "--reason", "cessationOfOperation")
        self.assertUsageError(["revoke", "bob", "--dir", d], "already revoked")

    def record(self):
        return json.loads((self.dir / "serials.json").read_text())

    def test_the_record_holds_every_certificate(self):
        entries = {e["serial"]: e for e in self.record()["certificates"]}
        for name in ("mapping", "planner", "alice", "bob"):
            e = entries[self.serial(self.cert(name))]
            self.assertEqual(e["name"], name)
            self.assertLessEqual({"serial", "name", "role", "not_after", "status"}, set(e), e)
        self.assertEqual(entries[self.serial(self.cert("mapping"))]["role"], "robot")

    def test_crl_rebuilds_a_pki_made_before_revocation(self):
        old = self.tmp / "legacy"
        shutil.copytree(self.dir, old)
        (old / "serials.json").unlink()
        (old / "identity_crl.pem").unlink()
        self.assertUsageError(["export", old, self.tmp / "legacy_out", "mapping"], "swap_pki.py crl")
        r = run("verify", old, "mapping", check=False)
        self.assertEqual(r.returncode, 1)
        self.assertIn("identity_crl.pem is missing", r.stdout)
        run("crl", "--dir", old)
        names = sorted(e["name"] for e in json.loads((old / "serials.json").read_text())["certificates"])
        self.assertEqual(names, sorted(p.name for p in (old / "identities").iterdir()))
        self.assertEqual(run("verify", old, "mapping").returncode, 0)
        before = openssl("crl", "-in", old / "identity_crl.pem", "-noout", "-crlnumber").stdout
        run("crl", "--dir", old)
        after = openssl("crl", "-in", old / "identity_crl.pem", "-noout", "-crlnumber").stdout
        self.assertNotEqual(before, after)


class DomainTest(UsageErrors, unittest.TestCase):
    """init --domain: the governance domain rule and every grant name only those domains."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp(prefix="swap_pki_test_"))
        cls.dir = cls.tmp / "pki"
        run("init", cls.dir, "--days", "30", "--domain", "7")
        run("issue", "sim", "--role", "robot", "--dir", cls.dir, "--days", "2")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def signed(self, p7s):
        r = openssl("smime", "-verify", "-text", "-in", p7s, "-CAfile", self.dir / "permissions_ca.pem")
        self.assertEqual(r.returncode, 0, r.stderr)
        return ET.fromstring(r.stdout)

    def domain_ids(self, domains):
        self.assertIsNotNone(domains)
        return [(c.tag, c.text) for c in domains]

    def test_only_domain_7(self):
        gov = self.signed(self.dir / "governance.p7s")
        rules = gov.findall("domain_access_rules/domain_rule")
        self.assertEqual(len(rules), 1)
        self.assertEqual(self.domain_ids(rules[0].find("domains")), [("id", "7")])
        perm = self.signed(self.dir / "identities" / "sim" / "permissions.p7s")
        rules = perm.findall("permissions/grant/allow_rule")
        self.assertEqual(len(rules), 1)
        self.assertEqual(self.domain_ids(rules[0].find("domains")), [("id", "7")])
        r = run("verify", self.dir, "sim")
        self.assertIn("domains:     7\n", r.stdout)
        self.assertIn("domains 7", run("issue", "mapping", "--role", "robot", "--dir", self.dir).stdout)

    def test_a_second_site_shares_the_cas_not_the_domains(self):
        site_b = self.tmp / "site-b"
        run("init", site_b, "--ca-from", self.dir, "--domain", "8")
        for f in ("identity_ca.pem", "permissions_ca.pem"):
            self.assertEqual((site_b / f).read_bytes(), (self.dir / f).read_bytes(), f)
        self.assertEqual(stat.S_IMODE((site_b / "identity_ca.key").stat().st_mode), 0o600)
        run("issue", "operator", "--role", "operator", "--dir", site_b)
        perm = self.signed(site_b / "identities" / "operator" / "permissions.p7s")
        self.assertEqual(self.domain_ids(perm.find("permissions/grant/allow_rule/domains")), [("id", "8")])
        self.assertEqual(run("verify", site_b, "operator").returncode, 0)
        self.assertUsageError(["init", self.tmp / "site-c", "--ca-from", self.tmp / "nothing"], "--ca-from")

    def test_parse_domains(self):
        self.assertEqual(swap_pki.parse_domains(None), list(range(0, 233)))
        self.assertEqual(swap_pki.parse_domains(["1,2", "4", "10-12 200"]), [1, 2, 4, 10, 11, 12, 200])
        self.assertEqual(swap_pki.format_domains([1, 2, 4, 10, 11, 12, 200]), "1-2, 4, 10-12, 200")
        self.assertIn("<id_range><min>0</min><max>232</max></id_range>",
                      swap_pki.domains_xml(swap_pki.parse_domains(None), 0))
        for bad in ("233", "-1", "x", "5-3", ""):
            with self.assertRaises(swap_pki.Error, msg=bad):
                swap_pki.parse_domains([bad])


if __name__ == "__main__":
    unittest.main()
