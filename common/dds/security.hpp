#pragma once
// DDS-Security for a swap participant: Fast DDS's builtin plugins (PKI-DH authentication,
// Access-Permissions access control, AES-GCM-GMAC cryptography) configured from a swap PKI
// directory made by tools/pki/swap_pki.py (layout and key handling in tools/pki/README.md):
//
//   PKI_DIR/identity_ca.pem  permissions_ca.pem  governance.p7s
//   PKI_DIR/identities/IDENTITY/cert.pem  key.pem  permissions.p7s
//
// The participant's certificate subject is CN=IDENTITY,OU=ROLE,O=swap; what it may publish and
// subscribe comes from its signed permissions (config/security/access.yaml), not from code.

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>

namespace swap::dds {

struct SecurityOptions {
  bool enabled = false;
  std::filesystem::path pki_dir = "/etc/swap/pki";
  std::string identity;  ///< the directory name under PKI_DIR/identities, e.g. "mapping"
  int domain = -1;       ///< the participant's DDS domain, which its grant must allow (-1: not checked)
};

/// From the environment: SWAP_SECURITY (on|off|1|0|true|false; no default: unset is a
/// ConfigError, so that a lost environment file never silently disables security), SWAP_PKI_DIR
/// (default /etc/swap/pki), SWAP_IDENTITY (default: `default_identity`, the service's short name
/// e.g. "mapping"). Throws swap::core::ConfigError for a malformed SWAP_SECURITY; the identity's
/// name is checked by applySecurity.
SecurityOptions securityFromEnvironment(const std::string& default_identity);

/// Fills the participant's property policy with the builtin plugins' properties (file:// URIs,
/// absolute paths). Does nothing when !o.enabled. First makes the checks Fast DDS makes when it
/// creates the participant, because Fast DDS 2.9.1 gives no reason for most failures (only
/// "Cannot create participant due to initialization error"): the certificate chains to
/// identity_ca.pem and is valid now, key.pem belongs to it, governance.p7s and permissions.p7s
/// verify against permissions_ca.pem, the permissions hold a grant for the certificate's subject
/// that is valid now and allows o.domain. Throws swap::core::ConfigError naming the missing, unreadable or invalid
/// file (or the bad identity name), e.g.
///   ".../identities/mapping/cert.pem: certificate rejected: certificate has expired (valid ... to ...)"
void applySecurity(const SecurityOptions& o, eprosima::fastdds::dds::DomainParticipantQos& qos);

/// Whether a participant's GUID prefix derives from this certificate subject, given in OpenSSL's
/// one-line form ("/O=swap/OU=ground/CN=ground", as a remote's identity token claims it). Fast
/// DDS's PKI-DH derives a secure participant's prefix from its certificate (0x80 | the first 47
/// bits of SHA-256 over the subject's DER) and refuses a handshake whose prefix does not match
/// the certificate presented, so a matching claim is the certificate's own subject; the token
/// alone is not checked by Fast DDS 2.9.1 and proves nothing.
bool subjectMatchesGuidPrefix(const std::string& oneline_subject, const std::array<uint8_t, 12>& prefix);

/// One line for a service's log: "DDS-Security on: identity mapping (CN=mapping,OU=robot,O=swap),
/// permissions /etc/swap/pki/identities/mapping/permissions.p7s" or the off state.
std::string describeSecurity(const SecurityOptions& o);

/// Routes Fast DDS's log to spdlog (the service log, stderr): every Fast DDS error, plus the
/// warnings of its security categories (SECURITY*), which alone carry the reason a remote
/// participant is rejected, e.g. "fastdds SECURITY_AUTHENTICATION: Invalidation error of
/// certificate  (unable to get local issuer certificate)". Drops the "No key material yet"
/// warnings every secure start produces; logs one message text at most every 30 s (a rejected
/// peer retries every second) with its repeat count. Fast DDS alone prints only errors, to
/// stdout. Process-wide (Fast DDS's log is global: raises its verbosity to Warning, replaces its
/// consumers); idempotent. Call it before creating a secure participant.
void logFastddsSecurityEvents();

}  // namespace swap::dds
