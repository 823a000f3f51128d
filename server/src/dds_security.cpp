#include "walk/server/dds_security.hpp"

#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "walk/server/dds_domain.hpp"

#ifndef WALK_DDS_SECURITY_PLUGIN_DIR
#define WALK_DDS_SECURITY_PLUGIN_DIR ""
#endif

namespace walk::server {
namespace {

const char* const kIdentityFiles[] = {"identity_ca.pem", "cert.pem",       "key.pem",        "crl.pem",
                                      "permissions_ca.pem", "governance.p7s", "permissions.p7s", "role"};

std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("security identity: cannot read '" + p.string() + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A path inside a Cyclone XML element: no markup characters.
std::string fileUri(const std::string& dir, const char* name) {
  const std::string p = dir + "/" + name;
  if (p.find_first_of("<>&\",") != std::string::npos)
    throw std::runtime_error("security identity: path '" + p + "' contains one of < > & \" , (not usable in a DDS configuration)");
  return "file:" + p;
}

// One plugin element of Cyclone's <Security> (Authentication, AccessControl, Cryptographic): its
// library (libNAME.so in dir, initialisation functions init_/finalize_FUNCTIONS) and the files of
// the identity it reads, each an element of its own.
struct IdentityFile {
  const char* element;
  const char* file;
};
std::string plugin(const std::string& lib_dir, const std::string& id_dir, const char* element, const char* name,
                   const char* functions, std::initializer_list<IdentityFile> files) {
  const std::string path = lib_dir.empty() ? std::string(name) : lib_dir + "/lib" + name + ".so";
  std::string x = std::string("<") + element + "><Library path=\"" + path + "\" initFunction=\"init_" + functions +
                  "\" finalizeFunction=\"finalize_" + functions + "\"/>";
  for (const IdentityFile& f : files) x += std::string("<") + f.element + ">" + fileUri(id_dir, f.file) + "</" + f.element + ">";
  return x + "</" + element + ">";
}

}  // namespace

SecurityIdentity loadSecurityIdentity(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path d = fs::absolute(dir, ec);
  if (ec || !fs::is_directory(d))
    throw std::runtime_error("security identity: '" + dir + "' is not a folder (make one with walk-security init DIR)");
  for (const char* f : kIdentityFiles)
    if (!fs::is_regular_file(d / f))
      throw std::runtime_error("security identity '" + d.string() + "': missing " + f + " (made by walk-security issue)");
  SecurityIdentity id;
  id.dir = d.lexically_normal().string();
  if (!id.dir.empty() && id.dir.back() == '/') id.dir.pop_back();
  id.role = readFile(d / "role");
  while (!id.role.empty() && (id.role.back() == '\n' || id.role.back() == ' ')) id.role.pop_back();
  if (id.role != "server" && id.role != "commander" && id.role != "observer")
    throw std::runtime_error("security identity '" + id.dir + "': role '" + id.role +
                             "' is not one of server, commander, observer");
  id.certificate_pem = readFile(d / "cert.pem");
  return id;
}

std::string securityPluginDir() {
  if (const char* e = std::getenv("WALK_DDS_SECURITY_PLUGINS"); e && *e) return e;
  return WALK_DDS_SECURITY_PLUGIN_DIR;
}

std::string securityDdsConfig(const SecurityIdentity& id) {
  const std::string lib = securityPluginDir();
  const std::string& d = id.dir;
  return "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\"><Security>" +
         plugin(lib, d, "Authentication", "dds_security_auth", "authentication",
                {{"IdentityCA", "identity_ca.pem"}, {"IdentityCertificate", "cert.pem"}, {"PrivateKey", "key.pem"}, {"CRL", "crl.pem"}}) +
         plugin(lib, d, "AccessControl", "dds_security_ac", "access_control",
                {{"PermissionsCA", "permissions_ca.pem"}, {"Governance", "governance.p7s"}, {"Permissions", "permissions.p7s"}}) +
         plugin(lib, d, "Cryptographic", "dds_security_crypto", "crypto", {}) + "</Security></Domain></CycloneDDS>";
}

std::string composeDdsConfig(const std::string& base, const SecurityIdentity* identity) {
  std::string config = base.empty() ? std::string(kLoopbackDdsConfig) : std::string(kInternalDdsConfig) + "," + base;
  if (identity) config += "," + securityDdsConfig(*identity);
  return config;
}

std::string ddsConfigFromEnvironment() {
  const char* e = std::getenv("CYCLONEDDS_URI");
  return e ? std::string(e) : std::string();
}

}  // namespace walk::server
