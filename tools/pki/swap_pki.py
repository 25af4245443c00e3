#!/usr/bin/env python3
"""swap_pki: the DDS-Security PKI of swap (Fast DDS builtin PKI-DH, Access-Control-Permissions).

  swap_pki.py init DIR [--days N] [--table FILE] [--domain N]... [--ca-from SITE_DIR]
                                                      identity CA, permissions CA, signed governance, empty CRL
  swap_pki.py issue NAME --role ROLE [--dir DIR] [--days N] [--not-before ISO] [--not-after ISO] [--force]
                                                      certificate, key and signed permissions of NAME
  swap_pki.py revoke NAME [--dir DIR] [--reason R]    revokes NAME's certificate, re-signs the CRL
  swap_pki.py crl [--dir DIR]                         re-signs the CRL (fresh next update)
  swap_pki.py verify [DIR] NAME                       checks an identity, prints what it may publish/subscribe
  swap_pki.py export DIR OUT NAME... [--group G]      what one host needs (no CA key) into OUT
  swap_pki.py table [--table FILE]                    prints the access table as the tool reads it

DIR defaults to $SWAP_PKI_DIR, else /etc/swap/pki (for issue, revoke, crl and verify). Python 3
standard library plus the openssl command. Usage errors exit 2 with one line on stderr; see README.md.
"""

import argparse
import datetime as dt
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from xml.sax.saxutils import escape

ROLES = ("robot", "ground", "operator")
ANY = "any"          # in roles: every name not reserved by another role
EVERYONE = "everyone"  # in topics: every identity
DOMAIN_MIN, DOMAIN_MAX = 0, 232  # swap's domains (UDP ports stay below 65536)
NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$")
TOPIC_RE = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_/.-]*$")
DEFAULT_TABLE = Path(__file__).resolve().parent.parent.parent / "config" / "security" / "access.yaml"
CA_DAYS = 3650
# What Fast DDS 2.9 accepts as a validity time (std::get_time "%Y-%m-%dT%T", read as local time).
GRANT_TIME = "%Y-%m-%dT%H:%M:%S"
CRL = "identity_crl.pem"  # Fast DDS: dds.sec.auth.builtin.PKI-DH.identity_crl
RECORD = "serials.json"   # every certificate issue signed; the CRL is made from it
REASONS = ("unspecified", "keyCompromise", "superseded", "cessationOfOperation")
# A CRL whose lastUpdate is in a host's future makes OpenSSL refuse every certificate.
CRL_BACKDATE = dt.timedelta(hours=1)


class Error(Exception):
    """A problem reported as one line, exit code 2."""


# --------------------------------------------------------------------------------------------
# The access table: a small, strict YAML subset (block mappings, flow lists, comments) read
# with the standard library only. Anything else is an error naming the line.

def _scalar(text, where):
    text = text.strip()
    if len(text) >= 2 and text[0] == text[-1] and text[0] in "\"'":
        return text[1:-1]
    if not text or text[0] in "&*!|>@`{[]}%," or text.startswith("- "):
        raise Error(f"{where}: unsupported value '{text}'")
    return text


def _strip_comment(line):
    out, quote = [], None
    for i, c in enumerate(line):
        if quote:
            if c == quote:
                quote = None
        elif c in "\"'":
            quote = c
        elif c == "#" and (i == 0 or line[i - 1] in " \t"):
            break
        out.append(c)
    return "".join(out).rstrip()


def parse_yaml_subset(text, origin):
    """Nested mappings whose leaves are scalars or one-line flow lists [a, b]."""
    root = {}
    stack = [(0, root)]  # (indent, mapping)
    pending = None  # (indent, parent mapping, key) of a "key:" awaiting a nested mapping
    for number, raw in enumerate(text.splitlines(), 1):
        where = f"{origin}:{number}"
        if "\t" in raw[: len(raw) - len(raw.lstrip())]:
            raise Error(f"{where}: tab in indentation")
        line = _strip_comment(raw)
        if not line.strip():
            continue
        indent = len(line) - len(line.lstrip(" "))
        body = line.strip()
        if body.startswith("- "):
            raise Error(f"{where}: block lists are not supported, write [a, b]")
        m = re.match(r"^((?:\"[^\"]*\")|(?:'[^']*')|[^:\"']+):(?:\s+(.*))?$", body)
        if not m:
            raise Error(f"{where}: expected 'key: value' or 'key:'")
        key = _scalar(m.group(1), where)
        value = m.group(2)
        if pending is not None:
            p_indent, p_parent, p_key = pending
            if indent > p_indent:
                child = {}
                p_parent[p_key] = child
                stack.append((indent, child))
            pending = None
        while len(stack) > 1 and indent < stack[-1][0]:
            stack.pop()
        if indent != stack[-1][0]:
            raise Error(f"{where}: inconsistent indentation")
        mapping = stack[-1][1]
        if key in mapping:
            raise Error(f"{where}: duplicate key '{key}'")
        if value is None or value == "":
            mapping[key] = None
            pending = (indent, mapping, key)
        elif value.startswith("["):
            if not value.endswith("]"):
                raise Error(f"{where}: a list must be on one line: [a, b]")
            inner = value[1:-1].strip()
            mapping[key] = [_scalar(x, where) for x in inner.split(",")] if inner else []
        else:
            mapping[key] = _scalar(value, where)
    return root


class AccessTable:
    """roles: role -> names (ANY = any other name); topics: topic -> {publish, subscribe}."""

    def __init__(self, path):
        self.path = Path(path)
        try:
            text = self.path.read_text(encoding="utf-8")
        except OSError as e:
            raise Error(f"cannot read the access table {path}: {e.strerror}")
        data = parse_yaml_subset(text, self.path.name)
        unknown = set(data) - {"roles", "topics"}
        if unknown:
            raise Error(f"{self.path.name}: unknown key '{sorted(unknown)[0]}' (expected roles, topics)")
        roles = data.get("roles")
        if not isinstance(roles, dict):
            raise Error(f"{self.path.name}: key 'roles': expected a mapping role -> [names]")
        self.roles = {}
        for role, names in roles.items():
            if role not in ROLES:
                raise Error(f"{self.path.name}: roles: unknown role '{role}' (one of {', '.join(ROLES)})")
            if not isinstance(names, list) or not names:
                raise Error(f"{self.path.name}: roles.{role}: expected a list of names")
            for n in names:
                if n != ANY and not NAME_RE.match(n):
                    raise Error(f"{self.path.name}: roles.{role}: invalid name '{n}'")
            self.roles[role] = list(names)
        owner = {}
        for role, names in self.roles.items():
            for n in names:
                if n != ANY and n in owner:
                    raise Error(f"{self.path.name}: name '{n}' is listed for both {owner[n]} and {role}")
                owner[n] = role
        self.owner = {n: r for n, r in owner.items() if n != ANY}
        topics = data.get("topics")
        if not isinstance(topics, dict) or not topics:
            raise Error(f"{self.path.name}: key 'topics': expected a mapping topic -> publish/subscribe")
        self.topics = {}
        for topic, rule in topics.items():
            if not TOPIC_RE.match(topic):
                raise Error(f"{self.path.name}: topics: invalid topic name '{topic}'")
            if not isinstance(rule, dict):
                raise Error(f"{self.path.name}: topics.{topic}: expected publish: [...] and subscribe: [...]")
            extra = set(rule) - {"publish", "subscribe"}
            if extra:
                raise Error(f"{self.path.name}: topics.{topic}: unknown key '{sorted(extra)[0]}'")
            entry = {}
            for kind in ("publish", "subscribe"):
                who = rule.get(kind, [])
                if who is None:
                    who = []
                if not isinstance(who, list):
                    raise Error(f"{self.path.name}: topics.{topic}.{kind}: expected a list")
                for w in who:
                    self._check_principal(w, f"topics.{topic}.{kind}")
                entry[kind] = list(who)
            self.topics[topic] = entry

    def _check_principal(self, who, where):
        if who == EVERYONE:
            return
        if who.endswith("/*"):
            if who[:-2] not in self.roles:
                raise Error(f"{self.path.name}: {where}: unknown role in '{who}'")
            return
        if who not in self.owner:
            raise Error(f"{self.path.name}: {where}: '{who}' is no name listed under roles")

    def check_identity(self, name, role):
        """Raises Error unless NAME may be issued for ROLE."""
        if role not in ROLES:
            raise Error(f"unknown role '{role}' (one of {', '.join(ROLES)})")
        if not NAME_RE.match(name):
            raise Error(f"invalid identity name '{name}' (letters, digits, '_', '.', '-'; at most 64)")
        if role not in self.roles:
            raise Error(f"role '{role}' has no names in {self.path.name}")
        owner = self.owner.get(name)
        if owner is not None and owner != role:
            raise Error(f"name '{name}' is reserved for role {owner} in {self.path.name}")
        if owner is None and ANY not in self.roles[role]:
            allowed = ", ".join(self.roles[role])
            raise Error(f"name '{name}' is not allowed for role {role} (allowed: {allowed})")

    def _applies(self, who, name, role):
        return who == EVERYONE or who == name or who == f"{role}/*"

    def rights(self, name, role):
        """(publish topics, subscribe topics) of NAME in ROLE, in table order."""
        pub = [t for t, r in self.topics.items() if any(self._applies(w, name, role) for w in r["publish"])]
        sub = [t for t, r in self.topics.items() if any(self._applies(w, name, role) for w in r["subscribe"])]
        return pub, sub


# --------------------------------------------------------------------------------------------
# openssl

def openssl(*args, stdin=None):
    try:
        r = subprocess.run(["openssl", *args], input=stdin, capture_output=True, text=True)
    except FileNotFoundError:
        raise Error("the openssl command is not installed (apt-get install openssl)")
    if r.returncode != 0:
        raise Error(f"openssl {args[0]} failed: {openssl_reason(r.stderr or r.stdout, r.returncode)}")
    return r.stdout


def openssl_reason(text, code):
    """The reason of the last OpenSSL error line ("<hex>:error:<code>:<lib>:<func>:<reason>:...")."""
    lines = [l for l in text.strip().splitlines() if l.strip()]
    for l in reversed(lines):
        m = re.match(r"^[0-9A-F]+:error:[0-9A-F]+:[^:]*:[^:]*:([^:]+)", l)
        if m:
            return m.group(1)
    return lines[-1] if lines else f"exit {code}"


def new_key(path):
    """An ECDSA P-256 private key (PKCS#8 PEM), mode 0600 from the start."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    os.close(fd)
    os.chmod(path, 0o600)
    openssl("genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:prime256v1",
            "-pkeyopt", "ec_param_enc:named_curve", "-out", str(path))
    os.chmod(path, 0o600)


def subject_rfc2253(name, role):
    """The subject as Fast DDS compares it: X509_NAME_print_ex(XN_FLAG_RFC2253), most specific first."""
    return f"CN={name},OU={role},O=swap"


def subject_openssl(name, role):
    """The same subject for openssl -subj (least specific first)."""
    return f"/O=swap/OU={role}/CN={name}"


def asn1_time(t):
    return t.astimezone(dt.timezone.utc).strftime("%Y%m%d%H%M%SZ")


def parse_time(text, option):
    try:
        t = dt.datetime.fromisoformat(text.replace("Z", "+00:00"))
    except ValueError:
        raise Error(f"{option}: not an ISO date/time: '{text}' (e.g. 2024-01-31 or 2024-01-31T12:00:00Z)")
    if t.tzinfo is None:
        t = t.replace(tzinfo=dt.timezone.utc)
    return t


def make_ca(dir_, stem, cn, days, key_usage):
    key, cert = dir_ / f"{stem}.key", dir_ / f"{stem}.pem"
    new_key(key)
    openssl("req", "-x509", "-new", "-key", str(key), "-sha256", "-days", str(days),
            "-subj", f"/O=swap/CN={cn}", "-set_serial", "0x" + os.urandom(8).hex(),
            "-addext", "basicConstraints=critical,CA:TRUE",
            "-addext", f"keyUsage=critical,{key_usage}",
            "-addext", "subjectKeyIdentifier=hash",
            "-out", str(cert))
    os.chmod(cert, 0o644)


def smime_sign(dir_, src, dst):
    """S/MIME clear-signed (multipart/signed, text/plain content), what Fast DDS reads with
    SMIME_read_PKCS7 + PKCS7_verify(PKCS7_TEXT)."""
    openssl("smime", "-sign", "-text", "-md", "sha256", "-in", str(src), "-out", str(dst),
            "-signer", str(dir_ / "permissions_ca.pem"), "-inkey", str(dir_ / "permissions_ca.key"))
    os.chmod(dst, 0o644)


def write_ca_config(dir_, tmp):
    """An `openssl ca` configuration of the identity CA whose database lives in TMP."""
    cnf = tmp / "ca.cnf"
    cnf.write_text(f"""[ca]
default_ca = swap_ca
[swap_ca]
dir = {tmp}
database = $dir/index.txt
serial = $dir/serial
crlnumber = $dir/crlnumber
new_certs_dir = $dir
certificate = {dir_ / 'identity_ca.pem'}
private_key = {dir_ / 'identity_ca.key'}
default_md = sha256
policy = swap_policy
preserve = yes
unique_subject = no
copy_extensions = none
x509_extensions = swap_identity
crl_extensions = swap_crl
[swap_policy]
organizationName = supplied
organizationalUnitName = supplied
commonName = supplied
[swap_identity]
basicConstraints = critical,CA:FALSE
keyUsage = critical,digitalSignature,keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
[swap_crl]
authorityKeyIdentifier = keyid:always
""")
    return cnf


def sign_certificate(dir_, csr, cert, not_before, not_after):
    """Signs CSR with the identity CA; `openssl ca` because it takes explicit start/end dates.
    Its database is a scratch one: DIR/serials.json is the record (see Revocation)."""
    with tempfile.TemporaryDirectory(prefix="swap_pki_") as tmp:
        tmp = Path(tmp)
        (tmp / "index.txt").write_text("")
        (tmp / "serial").write_text("01\n")
        cnf = write_ca_config(dir_, tmp)
        openssl("ca", "-batch", "-notext", "-config", str(cnf), "-rand_serial",
                "-startdate", asn1_time(not_before), "-enddate", asn1_time(not_after),
                "-in", str(csr), "-out", str(cert))
    os.chmod(cert, 0o644)


def openssl_major():
    """3 for OpenSSL 3.x; 0 for what is not OpenSSL (LibreSSL)."""
    m = re.match(r"^OpenSSL (\d+)\.", openssl("version"))
    return int(m.group(1)) if m else 0


def openssl_date(text):
    """A date as `openssl x509 -enddate` prints it: 'Jan  1 00:00:00 2021 GMT'."""
    return dt.datetime.strptime(text.strip(), "%b %d %H:%M:%S %Y %Z").replace(tzinfo=dt.timezone.utc)


def cert_info(cert):
    """serial (hex, as openssl prints it), not_after, name and role of a swap certificate."""
    out = openssl("x509", "-in", str(cert), "-noout", "-serial", "-enddate", "-subject", "-nameopt", "RFC2253")
    fields = dict(l.split("=", 1) for l in out.splitlines() if "=" in l)
    rdn = dict(p.split("=", 1) for p in fields.get("subject", "").strip().split(",") if "=" in p)
    return {"serial": fields["serial"].strip().upper(), "name": rdn.get("CN", ""), "role": rdn.get("OU", ""),
            "not_after": openssl_date(fields["notAfter"]).isoformat()}


# --------------------------------------------------------------------------------------------
# Domains: init --domain fixes them in the governance; issue reads them back from the signed
# governance.p7s, so the governance domain rule and every grant name the same domains.

def parse_domains(values):
    """Sorted domain ids from --domain values ('7', '7,9', '10-12'); all of swap's when none."""
    if not values:
        return list(range(DOMAIN_MIN, DOMAIN_MAX + 1))
    ids = set()
    for value in values:
        for part in [x for x in re.split(r"[,\s]+", value) if x] or [value]:
            m = re.match(r"^(\d+)(?:-(\d+))?$", part)
            lo, hi = (int(m.group(1)), int(m.group(2) or m.group(1))) if m else (-1, -1)
            if not (DOMAIN_MIN <= lo <= hi <= DOMAIN_MAX):
                raise Error(f"--domain: '{part}' is not a domain id or range in {DOMAIN_MIN}-{DOMAIN_MAX}")
            ids.update(range(lo, hi + 1))
    return sorted(ids)


def domain_runs(domains):
    """[(first, last)] of the consecutive runs of sorted DOMAINS."""
    runs = []
    for d in domains:
        if runs and d == runs[-1][1] + 1:
            runs[-1] = (runs[-1][0], d)
        else:
            runs.append((d, d))
    return runs


def format_domains(domains):
    return ", ".join(str(a) if a == b else f"{a}-{b}" for a, b in domain_runs(domains)) or "none"


def domains_xml(domains, indent):
    pad = " " * indent
    return "\n".join(f"{pad}<id>{a}</id>" if a == b else f"{pad}<id_range><min>{a}</min><max>{b}</max></id_range>"
                     for a, b in domain_runs(domains))


def read_domains(element):
    """Sorted domain ids of a <domains> element (<id> and <id_range>, as Fast DDS reads them)."""
    ids = set()
    if element is None:
        return []
    for child in element:
        if child.tag == "id":
            ids.add(int(child.text))
        elif child.tag == "id_range":
            lo = int(child.findtext("min") or DOMAIN_MIN)
            ids.update(range(lo, int(child.findtext("max") or DOMAIN_MAX) + 1))
    return sorted(ids)


def signed_content(dir_, p7s):
    """The content of P7S if it verifies against DIR/permissions_ca.pem, else None."""
    r = subprocess.run(["openssl", "smime", "-verify", "-text", "-in", str(p7s),
                        "-CAfile", str(dir_ / "permissions_ca.pem")], capture_output=True, text=True)
    return r.stdout if r.returncode == 0 else None


def governance_domains(dir_):
    """The domains of the signed governance's domain rule."""
    import xml.etree.ElementTree as ET
    text = signed_content(dir_, dir_ / "governance.p7s")
    if text is None:
        raise Error(f"{dir_ / 'governance.p7s'}: signature does not verify against permissions_ca.pem")
    return read_domains(ET.fromstring(text).find("domain_access_rules/domain_rule/domains"))


# --------------------------------------------------------------------------------------------
# Documents

def governance_xml(domains):
    return f"""<?xml version="1.0" encoding="utf-8"?>
<!-- swap DDS-Security governance (generated by tools/pki/swap_pki.py; signed as governance.p7s).
     Only authenticated participants of the swap PKI may join; discovery, liveliness, every
     topic's metadata and data are encrypted; every topic is access-controlled (permissions). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
{domains_xml(domains, 8)}
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
"""


def _topics_block(tag, topics):
    if not topics:
        return ""
    items = "\n".join(f"            <topic>{escape(t)}</topic>" for t in topics)
    return f"""        <{tag}>
          <topics>
{items}
          </topics>
        </{tag}>
"""


def permissions_xml(name, role, pub, sub, not_before, not_after, domains):
    # Fast DDS reads the validity with mktime (local time); swap hosts run in UTC.
    nb = not_before.astimezone(dt.timezone.utc).strftime(GRANT_TIME)
    na = not_after.astimezone(dt.timezone.utc).strftime(GRANT_TIME)
    return f"""<?xml version="1.0" encoding="utf-8"?>
<!-- Permissions of the swap identity {escape(name)} (role {role}), generated by tools/pki/swap_pki.py
     from access.yaml; signed as permissions.p7s. Everything not allowed here is denied. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="{escape(name)}">
      <subject_name>{escape(subject_rfc2253(name, role))}</subject_name>
      <validity>
        <not_before>{nb}</not_before>
        <not_after>{na}</not_after>
      </validity>
      <allow_rule>
        <domains>
{domains_xml(domains, 10)}
        </domains>
{_topics_block("publish", pub)}{_topics_block("subscribe", sub)}      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
"""


# --------------------------------------------------------------------------------------------
# Revocation. DIR/serials.json records every certificate issue signed (serial, name, role,
# not_after, status); identity_crl.pem is made from it by `openssl ca -gencrl` with an index.txt
# written for the occasion, so the record is the one truth and a lost CRL can always be re-made.

def now_utc():
    return dt.datetime.now(dt.timezone.utc).replace(microsecond=0)


def load_record(dir_):
    """DIR's record; made from the identities present if DIR predates it (saved by commit)."""
    path = dir_ / RECORD
    if not path.exists():
        record = {"crl_number": 1, "certificates": []}
        sync_record(dir_, record)
        return record
    try:
        record = json.loads(path.read_text(encoding="utf-8"))
        if not isinstance(record.get("crl_number"), int) or not isinstance(record.get("certificates"), list):
            raise ValueError("expected crl_number and certificates")
    except (OSError, ValueError) as e:
        raise Error(f"{path} is not a swap serial record ({e}); move it away and run swap_pki.py crl to rebuild it")
    return record


def sync_record(dir_, record):
    """Records the certificates of DIR/identities the record lacks (as valid); returns how many."""
    added = 0
    identities = dir_ / "identities"
    for cert in sorted(identities.glob("*/cert.pem")) if identities.is_dir() else []:
        if cert.parent.name.startswith("."):
            continue  # an interrupted issue's scratch directory
        info = cert_info(cert)
        if find_entry(record, info["serial"]) is None:
            record["certificates"].append(dict(info, status="valid"))
            added += 1
    return added


def save_record(dir_, record):
    """Written beside and renamed: a crash leaves the old record or the new one, never half."""
    tmp = dir_ / f".{RECORD}.new"
    tmp.write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")
    os.chmod(tmp, 0o600)
    os.replace(tmp, dir_ / RECORD)


def find_entry(record, serial):
    return next((e for e in record["certificates"] if e["serial"] == serial), None)


def mark_revoked(record, info, reason):
    """Revokes the certificate INFO describes (recording it first if the record lacks it)."""
    entry = find_entry(record, info["serial"])
    if entry is None:
        entry = dict(info, status="valid")
        record["certificates"].append(entry)
    entry.update(status="revoked", revoked=now_utc().isoformat(), reason=reason)
    return entry


def index_time(t):
    """openssl's index.txt time: UTCTime before 2050, GeneralizedTime from then on (RFC 5280)."""
    t = t.astimezone(dt.timezone.utc)
    return t.strftime("%y%m%d%H%M%SZ" if t.year < 2050 else "%Y%m%d%H%M%SZ")


def index_txt(record):
    lines = []
    for e in record["certificates"]:
        not_after = index_time(dt.datetime.fromisoformat(e["not_after"]))
        subject = subject_openssl(e["name"], e["role"])
        if e["status"] == "revoked":
            when = index_time(dt.datetime.fromisoformat(e["revoked"]))
            # RFC 5280: no reason code rather than "unspecified".
            rev = when if e.get("reason", "unspecified") == "unspecified" else f"{when},{e['reason']}"
            lines.append(f"R\t{not_after}\t{rev}\t{e['serial']}\tunknown\t{subject}")
        else:
            lines.append(f"V\t{not_after}\t\t{e['serial']}\tunknown\t{subject}")
    return "".join(l + "\n" for l in lines)


def crl_period(dir_):
    """openssl ca options making the CRL valid from a little before now to the identity CA's end:
    once nextUpdate has passed, OpenSSL (so Fast DDS) refuses every certificate checked against it."""
    now = now_utc()
    ca_end = openssl_date(openssl("x509", "-in", str(dir_ / "identity_ca.pem"), "-noout",
                                  "-enddate").split("=", 1)[1])
    if ca_end - now < dt.timedelta(hours=1):
        raise Error(f"the identity CA expires {ca_end.isoformat()}: a CRL cannot outlive it; re-initialize the PKI")
    if openssl_major() >= 3:
        return ["-crl_lastupdate", asn1_time(now - CRL_BACKDATE), "-crl_nextupdate", asn1_time(ca_end)], ca_end
    hours = int((ca_end - now).total_seconds() // 3600)  # OpenSSL 1.1: no explicit dates
    return ["-crlhours", str(hours)], now + dt.timedelta(hours=hours)


def write_crl(dir_, record):
    """Re-signs DIR/identity_crl.pem (PEM, signed by the identity CA) from RECORD."""
    period, next_update = crl_period(dir_)
    with tempfile.TemporaryDirectory(prefix="swap_pki_") as tmp:
        tmp = Path(tmp)
        (tmp / "index.txt").write_text(index_txt(record))
        (tmp / "crlnumber").write_text(f"{record['crl_number']:02X}\n")
        cnf = write_ca_config(dir_, tmp)
        openssl("ca", "-gencrl", "-config", str(cnf), *period, "-out", str(tmp / CRL))
        record["crl_number"] += 1
        save_record(dir_, record)
        shutil.copyfile(tmp / CRL, dir_ / f".{CRL}.new")
    os.chmod(dir_ / f".{CRL}.new", 0o644)
    os.replace(dir_ / f".{CRL}.new", dir_ / CRL)
    return next_update


def commit(dir_, record):
    """Saves RECORD first: should the CRL fail, the revocations are kept and `crl` re-makes it."""
    save_record(dir_, record)
    try:
        next_update = write_crl(dir_, record)
    except Error as e:
        raise Error(f"{e}; the record is saved, `swap_pki.py crl --dir {dir_}` re-makes {CRL}")
    revoked = sum(1 for e in record["certificates"] if e["status"] == "revoked")
    return f"{dir_ / CRL}: {revoked} revoked, next update {next_update.isoformat()}"


# --------------------------------------------------------------------------------------------
# Commands

def pki_dir(arg):
    return Path(arg or os.environ.get("SWAP_PKI_DIR") or "/etc/swap/pki")


def require_pki(dir_, ca_keys=True):
    if not dir_.is_dir():
        raise Error(f"PKI directory {dir_} does not exist (run: swap_pki.py init {dir_})")
    needed = ["identity_ca.pem", "permissions_ca.pem", "governance.p7s", "access.yaml"]
    if ca_keys:
        needed += ["identity_ca.key", "permissions_ca.key"]
    for f in needed:
        if not (dir_ / f).is_file():
            raise Error(f"{dir_ / f} is missing: {dir_} is not a swap PKI directory (swap_pki.py init)")


def cmd_init(a):
    dir_ = Path(a.dir)
    table = AccessTable(a.table)  # validate before writing anything
    domains = parse_domains(a.domain)
    if a.days < 1:
        raise Error(f"--days must be at least 1 (got {a.days})")
    if (dir_ / "identity_ca.key").exists() or (dir_ / "permissions_ca.key").exists():
        raise Error(f"{dir_} already holds a PKI; refusing to replace its CA keys")
    dir_.mkdir(mode=0o700, parents=True, exist_ok=True)
    os.chmod(dir_, 0o700)
    (dir_ / "identities").mkdir(mode=0o700, exist_ok=True)
    if a.ca_from:
        # Another site of the same organisation: its CAs, this site's domains. An identity issued
        # here authenticates there, and is refused there: its grant names only these domains.
        src = Path(a.ca_from)
        for stem in ("identity_ca", "permissions_ca"):
            for ext, mode in ((".key", 0o600), (".pem", 0o644)):
                if not (src / f"{stem}{ext}").is_file():
                    raise Error(f"--ca-from: {src / f'{stem}{ext}'} is missing (a PKI directory made by init)")
                shutil.copyfile(src / f"{stem}{ext}", dir_ / f"{stem}{ext}")
                os.chmod(dir_ / f"{stem}{ext}", mode)
    else:
        make_ca(dir_, "identity_ca", "swap identity CA", a.days, "keyCertSign,cRLSign")
        # The permissions CA signs the S/MIME documents itself: S/MIME verification wants
        # digitalSignature in its key usage.
        make_ca(dir_, "permissions_ca", "swap permissions CA", a.days, "keyCertSign,cRLSign,digitalSignature")
    shutil.copyfile(table.path, dir_ / "access.yaml")
    os.chmod(dir_ / "access.yaml", 0o644)
    (dir_ / "governance.xml").write_text(governance_xml(domains))
    smime_sign(dir_, dir_ / "governance.xml", dir_ / "governance.p7s")
    crl = commit(dir_, {"crl_number": 1, "certificates": []})
    print(f"initialized {dir_}: identity CA, permissions CA, governance (domains {format_domains(domains)}), "
          f"table {table.path}; CRL {crl}")


def issue_validity(a):
    """(not_before, not_after) of issue's options."""
    now = now_utc()
    not_before = parse_time(a.not_before, "--not-before") if a.not_before else now - dt.timedelta(minutes=5)
    if a.not_after:
        not_after = parse_time(a.not_after, "--not-after")
    else:
        if a.days < 1:
            raise Error(f"--days must be at least 1 (got {a.days})")
        not_after = not_before + dt.timedelta(days=a.days)
    if not_after <= not_before:
        raise Error("--not-after must be later than --not-before")
    return not_before, not_after


def build_identity(dir_, name, role, permissions):
    """Key, certificate and signed PERMISSIONS of NAME in DIR/identities/NAME. Built in a scratch
    directory beside the final one, then renamed: a failure leaves nothing."""
    out = dir_ / "identities" / name
    (dir_ / "identities").mkdir(mode=0o700, exist_ok=True)
    new = Path(tempfile.mkdtemp(prefix=f".{name}.", dir=dir_ / "identities"))
    try:
        os.chmod(new, 0o700)
        new_key(new / "key.pem")
        csr = new / "req.pem"
        openssl("req", "-new", "-key", str(new / "key.pem"), "-subj", subject_openssl(name, role), "-out", str(csr))
        sign_certificate(dir_, csr, new / "cert.pem", *permissions["validity"])
        csr.unlink()
        (new / "permissions.xml").write_text(permissions["xml"])
        os.chmod(new / "permissions.xml", 0o644)
        smime_sign(dir_, new / "permissions.xml", new / "permissions.p7s")
        info = cert_info(new / "cert.pem")
        if out.exists():
            shutil.rmtree(out)
        new.rename(out)
    finally:
        if new.exists():
            shutil.rmtree(new)
    return info


def cmd_issue(a):
    dir_ = pki_dir(a.dir)
    if a.role not in ROLES:
        raise Error(f"unknown role '{a.role}' (one of {', '.join(ROLES)})")
    require_pki(dir_)
    table = AccessTable(dir_ / "access.yaml")
    table.check_identity(a.name, a.role)
    not_before, not_after = issue_validity(a)
    out = dir_ / "identities" / a.name
    if out.exists() and not a.force:
        raise Error(f"identity '{a.name}' already exists in {out} (--force replaces it)")
    record = load_record(dir_)  # before signing: a broken record must not leave an unrecorded certificate
    old = cert_info(out / "cert.pem") if (out / "cert.pem").is_file() else None
    domains = governance_domains(dir_)
    pub, sub = table.rights(a.name, a.role)
    xml = permissions_xml(a.name, a.role, pub, sub, not_before, not_after, domains)
    info = build_identity(dir_, a.name, a.role, {"xml": xml, "validity": (not_before, not_after)})
    record["certificates"].append(dict(info, status="valid"))
    superseded = ""
    if old is not None and (find_entry(record, old["serial"]) or {}).get("status") != "revoked":
        mark_revoked(record, old, "superseded")  # the replaced certificate must stop working
        superseded = f"; revoked the certificate it replaces (serial {old['serial']}, superseded)"
    crl = commit(dir_, record)
    print(f"issued {a.name} ({subject_rfc2253(a.name, a.role)}) valid {not_before.isoformat()} .. "
          f"{not_after.isoformat()}, domains {format_domains(domains)}: publishes {len(pub)}, subscribes {len(sub)} "
          f"topics; in {out}{superseded}; CRL {crl}")


def cmd_revoke(a):
    dir_ = pki_dir(a.dir)
    if not NAME_RE.match(a.name):
        raise Error(f"invalid identity name '{a.name}' (letters, digits, '_', '.', '-'; at most 64)")
    require_pki(dir_)
    cert = dir_ / "identities" / a.name / "cert.pem"
    if not cert.is_file():
        raise Error(f"unknown identity '{a.name}': {cert} is missing")
    record = load_record(dir_)
    info = cert_info(cert)
    entry = find_entry(record, info["serial"])
    if entry is not None and entry["status"] == "revoked":
        raise Error(f"identity '{a.name}' is already revoked (serial {info['serial']}, {entry.get('reason')}, "
                    f"{entry.get('revoked')}); issue --force makes a new certificate")
    mark_revoked(record, info, a.reason)
    crl = commit(dir_, record)
    print(f"revoked {a.name} (serial {info['serial']}, {a.reason}); CRL {crl}")
    print("now copy identity_crl.pem to /etc/swap/pki on the robot and the ground station and restart their "
          "services (README.md, Revocation)")


def cmd_crl(a):
    dir_ = pki_dir(a.dir)
    require_pki(dir_)
    fresh = not (dir_ / RECORD).exists()
    record = load_record(dir_)
    added = 0 if fresh else sync_record(dir_, record)
    crl = commit(dir_, record)
    if fresh:
        print(f"made {dir_ / RECORD} from the {len(record['certificates'])} certificates in {dir_ / 'identities'}")
    elif added:
        print(f"recorded {added} certificates of {dir_ / 'identities'} missing from {dir_ / RECORD}")
    print(f"re-signed CRL {crl}")


def read_grant(xml_text):
    import xml.etree.ElementTree as ET
    root = ET.fromstring(xml_text)
    grant = root.find("permissions/grant")
    if grant is None:
        raise Error("permissions document without a grant")
    rule = grant.find("allow_rule")
    pub = [t.text for t in rule.findall("publish/topics/topic")] if rule is not None else []
    sub = [t.text for t in rule.findall("subscribe/topics/topic")] if rule is not None else []
    return {
        "subject": (grant.findtext("subject_name") or "").strip(),
        "not_before": grant.findtext("validity/not_before"),
        "not_after": grant.findtext("validity/not_after"),
        "default": grant.findtext("default"),
        "publish": pub,
        "subscribe": sub,
        "domains": read_domains(rule.find("domains")) if rule is not None else [],
    }


def verify_chain(dir_, cert):
    """(chain, problems): CERT against the identity CA and its CRL, as Fast DDS checks it."""
    crl = dir_ / CRL
    if not crl.is_file():
        crl_args, problems = [], [f"{crl} is missing: revocation is not checked (swap_pki.py crl, then export)"]
    else:
        crl_args, problems = ["-crl_check", "-CRLfile", str(crl)], []
    r = subprocess.run(["openssl", "verify", *crl_args, "-CAfile", str(dir_ / "identity_ca.pem"), str(cert)],
                       capture_output=True, text=True)
    if r.returncode == 0:
        return "ok", problems
    text = (r.stdout + r.stderr).strip().splitlines()
    reasons = [m.group(1) for m in (re.search(r"error \d+ at \d+ depth lookup: (.*)", l) for l in text) if m]
    chain = reasons[0] if reasons else (text[-1] if text else "does not verify")
    if chain == "certificate revoked" and (dir_ / RECORD).is_file():
        entry = find_entry(load_record(dir_), cert_info(cert)["serial"]) or {}
        if entry.get("status") == "revoked":
            chain += f" ({entry.get('reason')}, {entry.get('revoked')})"
    return chain, [f"certificate: {chain}"] + problems


def crl_summary(dir_):
    """'N revoked, next update DATE' of DIR/identity_crl.pem."""
    if not (dir_ / CRL).is_file():
        return "missing"
    text = openssl("crl", "-in", str(dir_ / CRL), "-noout", "-text")
    m = re.search(r"Next Update: (.*)", text)
    return f"{text.count('Serial Number:')} revoked, next update {m.group(1).strip() if m else 'none'}"


def verify_documents(dir_, out, subject):
    """(grant, problems) of OUT's signed permissions and DIR's governance."""
    problems = []
    content = signed_content(dir_, out / "permissions.p7s")
    if content is None:
        problems.append("permissions.p7s: signature does not verify against permissions_ca.pem "
                        "(rights below are from the unsigned permissions.xml)")
        content = (out / "permissions.xml").read_text()
    grant = read_grant(content)
    now = now_utc().strftime(GRANT_TIME)
    if not (grant["not_before"] or "") <= now <= (grant["not_after"] or ""):
        problems.append(f"the grant is not valid now ({now} UTC)")
    if grant["subject"] != subject:
        problems.append(f"permissions subject '{grant['subject']}' does not match the certificate's '{subject}'")
    try:
        governed = governance_domains(dir_)
        if grant["domains"] != governed:
            problems.append(f"the grant's domains ({format_domains(grant['domains'])}) differ from the "
                            f"governance's ({format_domains(governed)})")
    except Error:
        problems.append("governance.p7s: signature does not verify against permissions_ca.pem")
    return grant, problems


def cmd_verify(a):
    if len(a.args) == 1:
        dir_, name = pki_dir(None), a.args[0]
    elif len(a.args) == 2:
        dir_, name = Path(a.args[0]), a.args[1]
    else:
        raise Error("usage: swap_pki.py verify [DIR] NAME")
    require_pki(dir_, ca_keys=False)
    out = dir_ / "identities" / name
    for f in ("cert.pem", "key.pem", "permissions.xml", "permissions.p7s"):
        if not (out / f).is_file():
            raise Error(f"identity '{name}' is incomplete or unknown: {out / f} is missing")
    chain, problems = verify_chain(dir_, out / "cert.pem")
    subject = openssl("x509", "-in", str(out / "cert.pem"), "-noout", "-subject", "-nameopt", "RFC2253").strip()
    subject = subject.split("=", 1)[1].strip() if subject.startswith("subject") else subject
    dates = openssl("x509", "-in", str(out / "cert.pem"), "-noout", "-startdate", "-enddate").split("\n")
    pub_key = openssl("pkey", "-in", str(out / "key.pem"), "-pubout")
    cert_key = openssl("x509", "-in", str(out / "cert.pem"), "-noout", "-pubkey")
    if pub_key.strip() != cert_key.strip():
        problems.append("key.pem does not belong to cert.pem")
    grant, more = verify_documents(dir_, out, subject)
    problems += more
    print(f"identity:    {name}")
    print(f"subject:     {subject}")
    print(f"certificate: {chain}; " + "; ".join(d.strip() for d in dates if d.strip()))
    print(f"crl:         {crl_summary(dir_)}")
    print(f"grant:       {grant['not_before']} .. {grant['not_after']} (UTC), default {grant['default']}")
    print(f"domains:     {format_domains(grant['domains'])}")
    print("publish:     " + (", ".join(grant["publish"]) or "-"))
    print("subscribe:   " + (", ".join(grant["subscribe"]) or "-"))
    for p in problems:
        print(f"PROBLEM: {p}")
    return 1 if problems else 0


PUBLIC_FILES = ("identity_ca.pem", CRL, "permissions_ca.pem", "governance.p7s", "governance.xml", "access.yaml")
IDENTITY_FILES = ("cert.pem", "key.pem", "permissions.p7s", "permissions.xml")


def cmd_export(a):
    """Copies what the hosts running NAME... need, never a CA key, to OUT (e.g. a staging
    directory that becomes /etc/swap/pki on the robot). With --group, OUT is readable by that
    group (the services' user, `swap`) except the private keys, which stay owner-only (0600):
    each unit gets its own key as a systemd credential (LoadCredential=), so no service can read
    another's. Without --group, everything is owner-only."""
    dir_ = Path(a.dir)
    require_pki(dir_)
    out = Path(a.out)
    if out.resolve() == dir_.resolve():
        raise Error("OUT must differ from DIR")
    if not (dir_ / CRL).is_file():
        raise Error(f"{dir_ / CRL} is missing (a PKI made before revocation): run swap_pki.py crl --dir {dir_}")
    for name in a.names:
        for f in IDENTITY_FILES:
            if not (dir_ / "identities" / name / f).is_file():
                raise Error(f"identity '{name}' is incomplete or unknown: {dir_ / 'identities' / name / f} is missing")
    gid = None
    if a.group:
        import grp
        try:
            gid = grp.getgrnam(a.group).gr_gid
        except KeyError:
            raise Error(f"no such group '{a.group}'")
    dmode, kmode = (0o750, 0o600) if gid is not None else (0o700, 0o600)

    def place(src, dst, mode):
        shutil.copyfile(src, dst)
        os.chmod(dst, mode)
        if gid is not None and mode != kmode:
            os.chown(dst, -1, gid)

    def mkdir(d):
        d.mkdir(mode=dmode, parents=True, exist_ok=True)
        os.chmod(d, dmode)
        if gid is not None:
            os.chown(d, -1, gid)

    mkdir(out)
    mkdir(out / "identities")
    for f in PUBLIC_FILES:
        place(dir_ / f, out / f, 0o644)
    for name in a.names:
        mkdir(out / "identities" / name)
        for f in IDENTITY_FILES:
            place(dir_ / "identities" / name / f, out / "identities" / name / f, kmode if f == "key.pem" else 0o644)
    print(f"exported {', '.join(a.names)} to {out} (no CA keys)")


def cmd_table(a):
    table = AccessTable(a.table)
    for role, names in table.roles.items():
        print(f"role {role}: {', '.join(names)}")
    width = max(len(t) for t in table.topics)
    for topic, rule in table.topics.items():
        print(f"{topic:<{width}}  publish: {', '.join(rule['publish']) or '-'}; "
              f"subscribe: {', '.join(rule['subscribe']) or '-'}")
    return 0


class Parser(argparse.ArgumentParser):
    def error(self, message):
        raise Error(message)


def main(argv=None):
    p = Parser(prog="swap_pki.py", description="swap's DDS-Security PKI (see tools/pki/README.md)")
    sub = p.add_subparsers(dest="command", parser_class=Parser)
    s = sub.add_parser("init", help="create the CAs and the signed governance in DIR")
    s.add_argument("dir", metavar="DIR")
    s.add_argument("--days", type=int, default=CA_DAYS, help=f"CA validity (default {CA_DAYS})")
    s.add_argument("--table", default=str(DEFAULT_TABLE), help="access table (default config/security/access.yaml)")
    s.add_argument("--ca-from", metavar="SITE_DIR",
                   help="the CAs of another site's PKI directory (one organisation, one CA, a site per domain)")
    s.add_argument("--domain", action="append", metavar="N",
                   help=f"a domain the PKI serves: N, N,M or N-M; repeatable (default {DOMAIN_MIN}-{DOMAIN_MAX})")
    s = sub.add_parser("issue", help="issue an identity: certificate, key, signed permissions")
    s.add_argument("name", metavar="NAME")
    s.add_argument("--role", required=True, help="robot, ground or operator")
    s.add_argument("--dir", help="PKI directory (default $SWAP_PKI_DIR, else /etc/swap/pki)")
    s.add_argument("--days", type=int, default=365, help="certificate validity (default 365)")
    s.add_argument("--not-before", help="ISO start of validity (default now - 5 min)")
    s.add_argument("--not-after", help="ISO end of validity (default not-before + days)")
    s.add_argument("--force", action="store_true", help="replace an existing identity (revokes its certificate)")
    s = sub.add_parser("revoke", help="revoke an identity's certificate and re-sign the CRL")
    s.add_argument("name", metavar="NAME")
    s.add_argument("--dir", help="PKI directory (default $SWAP_PKI_DIR, else /etc/swap/pki)")
    s.add_argument("--reason", choices=REASONS, default="unspecified", help="CRL reason (default unspecified)")
    s = sub.add_parser("crl", help="re-sign the CRL (fresh next update); records a PKI made before revocation")
    s.add_argument("--dir", help="PKI directory (default $SWAP_PKI_DIR, else /etc/swap/pki)")
    s = sub.add_parser("verify", help="check an identity and print what it may publish/subscribe")
    s.add_argument("args", nargs="+", metavar="[DIR] NAME")
    s = sub.add_parser("export", help="copy what one host needs (no CA key) to OUT")
    s.add_argument("dir", metavar="DIR")
    s.add_argument("out", metavar="OUT")
    s.add_argument("names", metavar="NAME", nargs="+")
    s.add_argument("--group", help="make OUT readable by this group (the services' user, e.g. swap)")
    s = sub.add_parser("table", help="print the access table")
    s.add_argument("--table", default=str(DEFAULT_TABLE))
    try:
        a = p.parse_args(argv)
        if a.command is None:
            raise Error("a command is needed: init, issue, revoke, crl, verify, export or table (--help)")
        commands = {"init": cmd_init, "issue": cmd_issue, "revoke": cmd_revoke, "crl": cmd_crl, "verify": cmd_verify,
                    "export": cmd_export, "table": cmd_table}
        return commands[a.command](a) or 0
    except Error as e:
        print(f"swap_pki: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
