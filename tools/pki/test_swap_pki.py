#!/usr/bin/env python3
"""Unit test of tools/pki/swap_pki.py: runs init/issue into a temporary directory and checks the
result with the openssl command (chains, S/MIME signatures, expiry) and against the access table.

    python3 tools/pki/test_swap_pki.py      (or: python3 -m unittest discover -s tools/pki)
"""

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


class SwapPkiTest(unittest.TestCase):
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
                  "governance.xml", "governance.p7s", "access.yaml"):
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
        self.assertEqual(run("verify", out, "sim").returncode, 0)

    # ---- errors: exit 2, one line ----

    def assertUsageError(self, args, fragment):
        r = run(*args, check=False)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        self.assertIn(fragment, r.stderr)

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


if __name__ == "__main__":
    unittest.main()
