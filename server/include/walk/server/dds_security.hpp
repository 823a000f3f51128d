#pragma once
// DDS Security (docs/SECURITY.md): the identity folder made by walk-security, the Cyclone DDS
// <Security> configuration that turns authentication, access control and encryption on for a
// domain, and the composition of a domain's configuration (loopback default, a user's file or
// CYCLONEDDS_URI, plus security). No OpenSSL here (identity_check.hpp verifies remote identities).
#include <string>

namespace walk::server {

// One identity folder (walk-security issue): identity_ca.pem, cert.pem, key.pem, crl.pem,
// permissions_ca.pem, governance.p7s, permissions.p7s and role.
struct SecurityIdentity {
  std::string dir;              // absolute
  std::string role;             // server, commander or observer
  std::string certificate_pem;  // cert.pem's text (declared to the server, identity_check.hpp)
};

// Reads DIR (absolute or relative to the working directory). Throws std::runtime_error naming the
// missing or unreadable file, or a role that is not server, commander or observer.
SecurityIdentity loadSecurityIdentity(const std::string& dir);

// The <CycloneDDS><Domain Id="any"><Security>...</Security></Domain></CycloneDDS> fragment of an
// identity: Cyclone's builtin plugins (auth PKI-DH, access control with the permissions CA,
// AES-GCM crypto) from the folder walk_dds_security_plugin_dir() names.
std::string securityDdsConfig(const SecurityIdentity& identity);

// Where the plugins (libdds_security_{auth,ac,crypto}.so) are: $WALK_DDS_SECURITY_PLUGINS, else
// the folder found at build time (Debian: /usr/lib/<arch>/libddsc0debian), else "" (the loader's
// search path).
std::string securityPluginDir();

// The configuration of a domain: `base` (Cyclone XML text, "file://path", or a CYCLONEDDS_URI-style
// list; empty: the embedded loopback configuration) after the server's internal settings, plus the
// security fragment of `identity` when it is not null. The result is one Cyclone configuration
// list (comma-separated fragments; a later one overrides an earlier one).
std::string composeDdsConfig(const std::string& base, const SecurityIdentity* identity);

// The value of CYCLONEDDS_URI, or "" when unset.
std::string ddsConfigFromEnvironment();

// The prefix of the user data a secured client puts on its request writers: the certificate it
// authenticated with, so that the server can name the identity (identity_check.hpp).
inline constexpr const char* kIdentityUserDataPrefix = "walk-identity-certificate:";

}  // namespace walk::server
