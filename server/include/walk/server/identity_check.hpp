#pragma once
// The authenticated identity of a remote participant under DDS Security (docs/SECURITY.md,
// "Control authority"). Cyclone's authentication plugin accepts a participant only when the first
// 48 bits of its GUID are derived from its certificate's subject (DDS Security 9.3.3: a 1 bit, then
// the first 47 bits of SHA-256 of the DER-encoded subject name) and the certificate chains to the
// identity CA. A secured client declares its certificate in the user data of its request writers;
// the server accepts the declared subject only when it gives the participant's GUID, so the name
// is the authenticated one (a participant declaring another's certificate gets no name).
#include <cstdint>
#include <optional>
#include <string>

namespace walk::server {

// The subject (RFC 2253, e.g. "CN=commander,OU=commander,O=humanoid-walk") of the certificate in
// `user_data` (kIdentityUserDataPrefix + PEM) when it is signed by `identity_ca_pem` and its
// subject hash gives `participant_guid`'s first 6 bytes; std::nullopt otherwise.
std::optional<std::string> verifiedSubject(const unsigned char participant_guid[16], const void* user_data,
                                           std::size_t user_data_size, const std::string& identity_ca_pem);

// The name of an authenticated participant that declared no (valid) certificate.
std::string unnamedIdentity(const unsigned char participant_guid[16]);

}  // namespace walk::server
