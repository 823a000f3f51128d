#include "walk/server/dds_domain.hpp"

#include <dds/dds.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <map>
#include <mutex>
#include <stdexcept>

namespace walk::server {

const char* const kLoopbackDdsConfig =
    "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\">"
    "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>"
    "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
    "</Domain></CycloneDDS>";

void ensureDomain(std::uint32_t domain_id, const std::string& config) {
  static std::mutex mutex;
  static std::map<std::uint32_t, dds_entity_t> domains;
  std::lock_guard<std::mutex> lock(mutex);
  if (domains.count(domain_id)) return;
  const dds_entity_t d = dds_create_domain(domain_id, config.empty() ? kLoopbackDdsConfig : config.c_str());
  if (d < 0)
    throw std::runtime_error("DDS domain " + std::to_string(domain_id) + " could not be created: " + dds_strretcode(d));
  domains[domain_id] = d;
}

std::uint32_t testDomainId() { return 1 + static_cast<std::uint32_t>(::getpid()) % 200; }

std::string uniqueRobotName(const std::string& prefix) {
  static std::atomic<int> counter{0};
  return prefix + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
}

bool validRobotName(const std::string& name) {
  if (name.empty() || name.size() > 64 || !std::isalpha(static_cast<unsigned char>(name[0]))) return false;
  for (unsigned char c : name)
    if (!std::isalnum(c) && c != '_') return false;
  return true;
}

}  // namespace walk::server
