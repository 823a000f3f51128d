#include "walk/server/identity_check.hpp"

#include <openssl/bio.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/sha.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <cstdio>
#include <cstring>
#include <memory>

#include "walk/server/dds_security.hpp"

namespace walk::server {
namespace {

struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
using X509Ptr = std::unique_ptr<X509, X509Free>;

X509Ptr parsePem(const char* data, std::size_t size) {
  BIO* bio = BIO_new_mem_buf(data, static_cast<int>(size));
  if (!bio) return nullptr;
  X509Ptr x(PEM_read_bio_X509(bio, nullptr, nullptr, nullptr));
  BIO_free(bio);
  return x;
}

bool signedBy(X509* cert, X509* ca) {
  EVP_PKEY* key = X509_get0_pubkey(ca);
  return key && X509_verify(cert, key) == 1 && X509_check_issued(ca, cert) == X509_V_OK;
}

// DDS Security 9.3.3: bit 47 of the 48-bit prefix set, below it the first 47 bits of SHA-256 of
// the DER-encoded subject.
bool guidMatches(X509* cert, const unsigned char guid[16]) {
  unsigned char* der = nullptr;
  const int n = i2d_X509_NAME(X509_get_subject_name(cert), &der);
  if (n <= 0) return false;
  unsigned char hash[SHA256_DIGEST_LENGTH];
  SHA256(der, static_cast<std::size_t>(n), hash);
  OPENSSL_free(der);
  std::uint64_t h = 0, g = 0;
  for (int i = 0; i < 6; ++i) {
    h = h << 8 | hash[i];
    g = g << 8 | guid[i];
  }
  const std::uint64_t expected = (h >> 1) | (std::uint64_t{1} << 47);
  return expected == g;
}

std::string subjectText(X509* cert) {
  BIO* bio = BIO_new(BIO_s_mem());
  X509_NAME_print_ex(bio, X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* p = nullptr;
  const long n = BIO_get_mem_data(bio, &p);
  std::string s(p, static_cast<std::size_t>(n));
  BIO_free(bio);
  return s;
}

}  // namespace

std::optional<std::string> verifiedSubject(const unsigned char participant_guid[16], const void* user_data,
                                           std::size_t user_data_size, const std::string& identity_ca_pem) {
  const std::size_t prefix = std::strlen(kIdentityUserDataPrefix);
  if (!user_data || user_data_size <= prefix || std::memcmp(user_data, kIdentityUserDataPrefix, prefix) != 0)
    return std::nullopt;
  X509Ptr cert = parsePem(static_cast<const char*>(user_data) + prefix, user_data_size - prefix);
  X509Ptr ca = parsePem(identity_ca_pem.data(), identity_ca_pem.size());
  if (!cert || !ca || !signedBy(cert.get(), ca.get()) || !guidMatches(cert.get(), participant_guid)) return std::nullopt;
  return subjectText(cert.get());
}

std::string unnamedIdentity(const unsigned char participant_guid[16]) {
  char text[96];
  std::snprintf(text, sizeof text, "authenticated participant %02x%02x%02x%02x%02x%02x (no certificate declared)",
                participant_guid[0], participant_guid[1], participant_guid[2], participant_guid[3], participant_guid[4],
                participant_guid[5]);
  return text;
}

}  // namespace walk::server
