#include "dds/security.hpp"

#include <fastdds/dds/log/Log.hpp>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <spdlog/spdlog.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <mutex>
#include <regex>
#include <sstream>
#include <vector>

#include "core/config.hpp"

namespace swap::dds {

namespace {

namespace fdds = eprosima::fastdds::dds;
using core::envOr;

// The names swap_pki.py issues: no '/', never starting with '.', so never a path outside PKI_DIR.
bool validIdentity(const std::string& name) {
  static const std::regex re("^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$");
  return std::regex_match(name, re);
}

std::filesystem::path readable(const std::filesystem::path& file, const SecurityOptions& o,
                               const std::string& hint = "") {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw core::ConfigError(
        file.string(), "",
        std::string("cannot read (") + (err ? std::strerror(err) : "unreadable") + "): DDS security for identity '" +
            o.identity + "' needs it (SWAP_PKI_DIR=" + o.pki_dir.string() + ", made by tools/pki/swap_pki.py)" + hint);
  }
  return file;
}

// The identity's private key: the unit's credential (systemd LoadCredential=IDENTITY.key:...,
// which only that unit can read) when there is one, else the PKI directory's key.pem.
std::filesystem::path privateKey(const SecurityOptions& o) {
  const std::string credentials = envOr("CREDENTIALS_DIRECTORY", "");
  if (!credentials.empty()) {
    const auto credential = std::filesystem::path(credentials) / (o.identity + ".key");
    // Not a PEM file: the unit's SetCredential= default ("absent"), no key was loaded.
    std::ifstream in(credential, std::ios::binary);
    char head[11] = {};
    if (in.read(head, 10) && std::string(head) == "-----BEGIN") return credential;
  }
  return o.pki_dir / "identities" / o.identity / "key.pem";
}

std::string fileUri(const std::filesystem::path& file) {
  return "file://" + std::filesystem::absolute(file).lexically_normal().string();
}

void setProperty(fdds::DomainParticipantQos& qos, const std::string& name, const std::string& value) {
  auto& props = qos.properties().properties();
  for (auto& p : props) {
    if (p.name() == name) {
      p.value(value);
      return;
    }
  }
  props.emplace_back(name, value);
}

// ---- The checks Fast DDS makes when it creates the participant, made first with a reason. ----
// Fast DDS 2.9.1 reports a rejected certificate only as a warning (hidden at its default
// verbosity) and a bad permissions or governance signature not at all ("Cannot create
// participant due to initialization error"), so swap checks the same things itself.

template <class T, void (*F)(T*)>
struct Deleter {
  void operator()(T* p) const { F(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using PKey = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

[[noreturn]] void invalid(const std::filesystem::path& file, const std::string& problem) {
  throw core::ConfigError(file.string(), "", problem);
}

std::string opensslReason() {
  const unsigned long e = ERR_peek_last_error();
  ERR_clear_error();
  if (!e) return "";
  const char* reason = ERR_reason_error_string(e);
  return reason ? reason : "";
}

std::string bioText(BIO* bio) {
  BUF_MEM* mem = nullptr;
  BIO_get_mem_ptr(bio, &mem);
  return mem && mem->data ? std::string(mem->data, mem->length) : std::string();
}

std::string asn1Time(const ASN1_TIME* t) {
  Bio out(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(out.get(), t);
  return bioText(out.get());
}

X509Ptr loadCertificate(const std::filesystem::path& file) {
  Bio in(BIO_new_file(file.c_str(), "r"));
  X509Ptr cert(in ? PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!cert) invalid(file, "not a PEM certificate (" + opensslReason() + ")");
  return cert;
}

Store storeOf(X509* ca) {
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  return store;
}

// The subject as Fast DDS prints it to compare with the permissions: RFC 2253, most specific first.
std::string subjectRfc2253(X509* cert) {
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  return bioText(out.get());
}

// Fast DDS compares subject names attribute by attribute, ignoring blanks around each.
std::string normalizedSubject(const std::string& s) {
  std::string out, part;
  std::istringstream in(s);
  while (std::getline(in, part, ',')) {
    const auto b = part.find_first_not_of(' ');
    const auto e = part.find_last_not_of(' ');
    if (!out.empty()) out += ',';
    if (b != std::string::npos) out += part.substr(b, e - b + 1);
  }
  return out;
}

std::string between(const std::string& text, const std::string& open, const std::string& close, size_t from = 0) {
  const auto b = text.find(open, from);
  if (b == std::string::npos) return "";
  const auto e = text.find(close, b + open.size());
  return e == std::string::npos ? "" : text.substr(b + open.size(), e - b - open.size());
}

// Fast DDS reads grant times with std::get_time("%Y-%m-%dT%T") and std::mktime (local time).
bool grantTime(const std::string& text, std::time_t& out) {
  std::tm tm{};
  std::istringstream in(text);
  in >> std::get_time(&tm, "%Y-%m-%dT%T");
  if (in.fail()) return false;
  tm.tm_isdst = -1;
  out = std::mktime(&tm);
  return true;
}

// The signed document's content, or a ConfigError when it is not signed by `ca`.
std::string verifiedSmime(const std::filesystem::path& file, X509* ca, const std::filesystem::path& ca_file) {
  Bio in(BIO_new_file(file.c_str(), "r"));
  BIO* raw_content = nullptr;
  Pkcs7 p7(in ? SMIME_read_PKCS7(in.get(), &raw_content) : nullptr);
  Bio content(raw_content);
  if (!p7) invalid(file, "not an S/MIME signed document (" + opensslReason() + ")");
  Store store = storeOf(ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1)
    invalid(file, "signature does not verify against " + ca_file.string() + " (" + opensslReason() +
                      "): altered, or signed by another permissions CA");
  return bioText(out.get());
}

using Crl = std::unique_ptr<X509_CRL, Deleter<X509_CRL, X509_CRL_free>>;

// The identity CA's revocation list, as Fast DDS loads it (identity_crl): signed by the CA and
// not past its next update, or Fast DDS would refuse every certificate it checks against it.
Crl loadCrl(const std::filesystem::path& file, X509* ca, const std::filesystem::path& ca_file) {
  Bio in(BIO_new_file(file.c_str(), "r"));
  Crl crl(in ? PEM_read_bio_X509_CRL(in.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!crl) invalid(file, "not a PEM certificate revocation list (" + opensslReason() + ")");
  PKey ca_key(X509_get_pubkey(ca));
  if (!ca_key || X509_CRL_verify(crl.get(), ca_key.get()) != 1) {
    ERR_clear_error();
    invalid(file, "not signed by " + ca_file.string() + " (made for another PKI?)");
  }
  const ASN1_TIME* next = X509_CRL_get0_nextUpdate(crl.get());
  if (next && X509_cmp_current_time(next) <= 0)
    invalid(file, "expired at " + asn1Time(next) +
                      ": every certificate would be refused; re-sign it with tools/pki/swap_pki.py crl and copy it to "
                      "every host");
  return crl;
}

void checkIdentity(const std::filesystem::path& ca_file, const std::filesystem::path& crl_file,
                   const std::filesystem::path& cert_file, const std::filesystem::path& key_file, X509* cert) {
  X509Ptr ca = loadCertificate(ca_file);
  Store store = storeOf(ca.get());
  Crl crl = loadCrl(crl_file, ca.get(), ca_file);
  X509_STORE_add_crl(store.get(), crl.get());
  StoreCtx ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr);
  X509_STORE_CTX_set_flags(ctx.get(), X509_V_FLAG_CHECK_SS_SIGNATURE | X509_V_FLAG_POLICY_CHECK | X509_V_FLAG_CRL_CHECK);
  if (X509_verify_cert(ctx.get()) != 1) {
    const int err = X509_STORE_CTX_get_error(ctx.get());
    std::string why = X509_verify_cert_error_string(err);
    if (err == X509_V_ERR_CERT_HAS_EXPIRED || err == X509_V_ERR_CERT_NOT_YET_VALID)
      why += " (valid " + asn1Time(X509_get0_notBefore(cert)) + " to " + asn1Time(X509_get0_notAfter(cert)) + ")";
    else if (err == X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY || err == X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT)
      why += ": not issued by " + ca_file.string();
    else if (err == X509_V_ERR_CERT_REVOKED)
      why += " in " + crl_file.string() + ": issue a new one (tools/pki/swap_pki.py issue --force)";
    ERR_clear_error();
    invalid(cert_file, "certificate rejected: " + why);
  }
  Bio in(BIO_new_file(key_file.c_str(), "r"));
  PKey key(in ? PEM_read_bio_PrivateKey(in.get(), nullptr, nullptr, const_cast<char*>("")) : nullptr);
  if (!key) invalid(key_file, "not an unencrypted PEM private key (" + opensslReason() + ")");
  if (X509_check_private_key(cert, key.get()) != 1) {
    ERR_clear_error();
    invalid(key_file, "private key does not belong to " + cert_file.string());
  }
}

// Whether a grant's <domains> (<id>N</id>, <id_range><min>A</min><max>B</max></id_range>)
// hold `domain`; `listed` gets them as text ("17, 20-22").
bool grantsDomain(const std::string& grant, int domain, std::string& listed) {
  const std::string domains = between(grant, "<domains>", "</domains>");
  bool found = false;
  auto number = [](const std::string& t, int fallback) {
    try {
      return t.empty() ? fallback : std::stoi(t);
    } catch (const std::exception&) {
      return -1;
    }
  };
  for (size_t at = 0; at < domains.size();) {
    const auto id = domains.find("<id>", at), range = domains.find("<id_range>", at);
    if (id == std::string::npos && range == std::string::npos) break;
    int lo = 0, hi = 0;
    if (range == std::string::npos || (id != std::string::npos && id < range)) {
      lo = hi = number(between(domains, "<id>", "</id>", id), -1);
      at = id + 4;
    } else {
      const std::string r = between(domains, "<id_range>", "</id_range>", range);
      lo = number(between(r, "<min>", "</min>"), 0);
      hi = number(between(r, "<max>", "</max>"), 232);
      at = range + 10;
    }
    listed +=
        (listed.empty() ? "" : ", ") + (lo == hi ? std::to_string(lo) : std::to_string(lo) + "-" + std::to_string(hi));
    found = found || (domain >= lo && domain <= hi);
  }
  return found;
}

void checkPermissions(const std::filesystem::path& file, const std::string& content, X509* cert, int domain) {
  const std::string subject = subjectRfc2253(cert);
  const std::time_t now = std::time(nullptr);
  std::string found_out_of_time;
  for (size_t at = content.find("<grant"); at != std::string::npos; at = content.find("<grant", at + 1)) {
    const auto end = content.find("</grant>", at);
    if (end == std::string::npos) break;
    const std::string grant = content.substr(at, end - at);
    if (normalizedSubject(between(grant, "<subject_name>", "</subject_name>")) != normalizedSubject(subject)) continue;
    std::time_t nb = 0, na = 0;
    const std::string nb_text = between(grant, "<not_before>", "</not_before>");
    const std::string na_text = between(grant, "<not_after>", "</not_after>");
    if (!grantTime(nb_text, nb) || !grantTime(na_text, na) || now < nb || now > na) {
      found_out_of_time = nb_text + " to " + na_text;
      continue;
    }
    std::string listed;
    if (domain < 0 || grantsDomain(grant, domain, listed)) return;
    invalid(file, "the grant for '" + subject + "' allows domain(s) " + listed + ", not domain " +
                      std::to_string(domain) +
                      ": an identity of another site or mission (its PKI was made with "
                      "swap_pki.py init --domain), or SWAP_DOMAIN_ID is not this site's");
  }
  if (!found_out_of_time.empty())
    invalid(file, "the grant for '" + subject + "' is not valid now (valid " + found_out_of_time + ")");
  invalid(file, "no grant for the certificate's subject '" + subject + "'");
}

// Fast DDS errors, and the warnings of its security categories, to spdlog. A rejected remote
// participant retries its handshake every second, so one message text is logged at most once
// per interval, with the count of repeats.
class SpdlogConsumer : public fdds::LogConsumer {
 public:
  void Consume(const fdds::Log::Entry& entry) override {
    const std::string category = entry.context.category ? entry.context.category : "";
    std::string message = entry.message;  // some end with std::endl
    while (!message.empty() && std::isspace(static_cast<unsigned char>(message.back()))) message.pop_back();
    if (message.empty()) return;  // e.g. "[SECURITY Error]  -> validate_local_identity": the reason came before
    const bool error = entry.kind == fdds::Log::Kind::Error;
    if (!error) {
      if (entry.kind != fdds::Log::Kind::Warning || category.rfind("SECURITY", 0) != 0) return;
      // Normal while two participants exchange keys: dozens at every start.
      if (message == "No key material yet") return;
    }
    const auto now = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> lock(mutex_);
    auto& seen = seen_[category + ": " + message];
    if (seen.logged && now - seen.last < kInterval) {
      ++seen.repeats;
      return;
    }
    const std::string repeats = seen.repeats ? " (repeated " + std::to_string(seen.repeats) + " times)" : "";
    seen = {true, now, 0};
    if (error) spdlog::error("fastdds {}: {}{}", category, message, repeats);
    else spdlog::warn("fastdds {}: {}{}", category, message, repeats);
    if (seen_.size() > 1024) seen_.clear();
  }

 private:
  static constexpr std::chrono::seconds kInterval{30};
  struct Seen {
    bool logged = false;
    std::chrono::steady_clock::time_point last{};
    uint64_t repeats = 0;
  };
  std::mutex mutex_;
  std::map<std::string, Seen> seen_;
};

}  // namespace

SecurityOptions securityFromEnvironment(const std::string& default_identity) {
  SecurityOptions o;
  std::string flag = envOr("SWAP_SECURITY", "");
  // Secure unless told otherwise: a lost or renamed swap.env must not give unsecured services.
  if (flag.empty())
    throw core::ConfigError("environment", "SWAP_SECURITY",
                            "is not set: set SWAP_SECURITY=on (DDS-Security with the identities in SWAP_PKI_DIR) or "
                            "write SWAP_SECURITY=off to run without it (packaged services: /etc/swap/swap.env)");
  for (auto& c : flag) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (flag == "on" || flag == "1" || flag == "true") o.enabled = true;
  else if (flag == "off" || flag == "0" || flag == "false") o.enabled = false;
  else
    throw core::ConfigError("environment", "SWAP_SECURITY",
                            "must be on, off, 1, 0, true or false (got '" + envOr("SWAP_SECURITY", "") + "')");
  o.pki_dir = envOr("SWAP_PKI_DIR", "/etc/swap/pki");
  o.identity = envOr("SWAP_IDENTITY", default_identity);
  return o;  // the identity's name is checked where it becomes a path (applySecurity)
}

void applySecurity(const SecurityOptions& o, fdds::DomainParticipantQos& qos) {
  if (!o.enabled) return;
  if (!validIdentity(o.identity))
    throw core::ConfigError("environment", "SWAP_IDENTITY",
                            "not a swap identity name (letters, digits, '_', '.', '-'; got '" + o.identity + "')");
  const auto& dir = o.pki_dir;
  const auto id = dir / "identities" / o.identity;
  if (!std::filesystem::is_directory(dir))
    throw core::ConfigError(dir.string(), "",
                            "no such PKI directory (SWAP_PKI_DIR; create it with tools/pki/swap_pki.py init)");
  if (!std::filesystem::is_directory(id))
    throw core::ConfigError(id.string(), "",
                            "no such identity in the PKI (issue it with tools/pki/swap_pki.py issue " + o.identity +
                                " --role ROLE)");
  const auto identity_ca = readable(dir / "identity_ca.pem", o);
  const auto identity_crl = readable(dir / "identity_crl.pem", o);
  const auto permissions_ca = readable(dir / "permissions_ca.pem", o);
  const auto governance = readable(dir / "governance.p7s", o);
  const auto cert = readable(id / "cert.pem", o);
  // Packaged services keep keys root-only and get their own as a credential (deploy/README.md).
  const auto key = readable(
      privateKey(o), o,
      "; a packaged service reads it as the systemd credential " + o.identity + ".key (LoadCredential= in its unit)");
  const auto permissions = readable(id / "permissions.p7s", o);

  X509Ptr certificate = loadCertificate(cert);
  checkIdentity(identity_ca, identity_crl, cert, key, certificate.get());
  X509Ptr permissions_ca_cert = loadCertificate(permissions_ca);
  verifiedSmime(governance, permissions_ca_cert.get(), permissions_ca);
  checkPermissions(permissions, verifiedSmime(permissions, permissions_ca_cert.get(), permissions_ca),
                   certificate.get(), o.domain);

  setProperty(qos, "dds.sec.auth.plugin", "builtin.PKI-DH");
  setProperty(qos, "dds.sec.auth.builtin.PKI-DH.identity_ca", fileUri(identity_ca));
  setProperty(qos, "dds.sec.auth.builtin.PKI-DH.identity_crl", fileUri(identity_crl));
  setProperty(qos, "dds.sec.auth.builtin.PKI-DH.identity_certificate", fileUri(cert));
  setProperty(qos, "dds.sec.auth.builtin.PKI-DH.private_key", fileUri(key));
  setProperty(qos, "dds.sec.access.plugin", "builtin.Access-Permissions");
  setProperty(qos, "dds.sec.access.builtin.Access-Permissions.permissions_ca", fileUri(permissions_ca));
  setProperty(qos, "dds.sec.access.builtin.Access-Permissions.governance", fileUri(governance));
  setProperty(qos, "dds.sec.access.builtin.Access-Permissions.permissions", fileUri(permissions));
  setProperty(qos, "dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

namespace {

// The subject's DER digest with each attribute value encoded as `type` (certificates made by
// openssl carry UTF8String; PrintableString is the other common choice).
bool subjectDigest(const std::vector<std::pair<std::string, std::string>>& rdns, int type, unsigned char* md) {
  std::unique_ptr<X509_NAME, Deleter<X509_NAME, X509_NAME_free>> name(X509_NAME_new());
  for (const auto& [key, value] : rdns)
    if (X509_NAME_add_entry_by_txt(name.get(), key.c_str(), type, reinterpret_cast<const unsigned char*>(value.data()),
                                   static_cast<int>(value.size()), -1, 0) != 1) {
      ERR_clear_error();
      return false;
    }
  unsigned int length = 0;
  return X509_NAME_digest(name.get(), EVP_sha256(), md, &length) == 1 && length == 32;
}

}  // namespace

bool subjectMatchesGuidPrefix(const std::string& oneline_subject, const std::array<uint8_t, 12>& prefix) {
  if ((prefix[0] & 0x80) == 0 || oneline_subject.size() < 2 || oneline_subject[0] != '/') return false;
  std::vector<std::pair<std::string, std::string>> rdns;
  std::stringstream in(oneline_subject.substr(1));
  for (std::string part; std::getline(in, part, '/');) {
    const auto eq = part.find('=');
    if (eq == std::string::npos || eq == 0) return false;  // a value holding '/' or '=' is no swap subject
    rdns.emplace_back(part.substr(0, eq), part.substr(eq + 1));
  }
  // The 47 bits after the flag bit, realigned to the digest's first six bytes.
  unsigned char expected[6];
  for (int i = 0; i < 5; ++i) expected[i] = static_cast<unsigned char>((prefix[i] << 1) | (prefix[i + 1] >> 7));
  expected[5] = static_cast<unsigned char>(prefix[5] << 1);
  for (const int type : {V_ASN1_UTF8STRING, V_ASN1_PRINTABLESTRING}) {
    unsigned char md[32];
    if (!subjectDigest(rdns, type, md)) continue;
    md[5] &= 0xFE;
    if (std::memcmp(md, expected, 6) == 0) return true;
  }
  return false;
}

std::string describeSecurity(const SecurityOptions& o) {
  if (!o.enabled)
    return "DDS-Security OFF (SWAP_SECURITY=off): any participant on the network may read and write every topic";
  const auto id = o.pki_dir / "identities" / o.identity;
  std::string subject;
  try {
    X509Ptr cert = loadCertificate(id / "cert.pem");
    subject = " (" + subjectRfc2253(cert.get()) + ")";
  } catch (const core::ConfigError&) {
  }
  return "DDS-Security on: identity " + o.identity + subject + ", key " + privateKey(o).string() + ", permissions " +
         (id / "permissions.p7s").string() + ", revocation list " + (o.pki_dir / "identity_crl.pem").string();
}

void logFastddsSecurityEvents() {
  static std::once_flag once;
  std::call_once(once, [] {
    fdds::Log::ClearConsumers();
    fdds::Log::RegisterConsumer(std::make_unique<SpdlogConsumer>());
    fdds::Log::SetVerbosity(fdds::Log::Kind::Warning);
  });
}

}  // namespace swap::dds
