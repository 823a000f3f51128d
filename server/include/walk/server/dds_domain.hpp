#pragma once
// The DDS domain of a process. Every domain this project creates is configured explicitly (never
// Cyclone's default, which uses the external interface and multicast): by default the embedded
// loopback configuration (server/config/cyclonedds-loopback.xml: interface lo, no multicast,
// unicast discovery to 127.0.0.1), or a configuration the user names.
#include <cstdint>
#include <string>

namespace walk::server {

extern const char* const kLoopbackDdsConfig;
// The internal settings of kLoopbackDdsConfig alone (write-history watermarks, heartbeat interval):
// put before a user's configuration (composeDdsConfig, dds_security.hpp).
extern const char* const kInternalDdsConfig;

// Creates domain `domain_id` in this process with `config` (XML text, or "file://path"; empty: the
// loopback configuration) unless it exists already. Thread safe. Throws std::runtime_error with
// Cyclone's message.
void ensureDomain(std::uint32_t domain_id, const std::string& config = "");

// A domain id for a test process (1..200, from the process id) and a robot namespace unique to it,
// so parallel tests neither share traffic nor topics.
std::uint32_t testDomainId();
std::string uniqueRobotName(const std::string& prefix);

// Routes Cyclone DDS's own log (warnings about malformed samples, ...) of this process through a
// rate limiter to spdlog: the first kDdsLogBurst lines of an interval of kDdsLogInterval_s are
// logged, the rest counted and summarised once at the end of the interval ("N more DDS log lines
// suppressed"). Idempotent. Returns the number of lines suppressed so far.
inline constexpr int kDdsLogBurst = 10;
inline constexpr double kDdsLogInterval_s = 10.0;
void installDdsLogLimiter();
std::uint64_t ddsLogLinesSuppressed();
std::uint64_t ddsLogLinesSeen();

// A robot name is a ROS 2 name token: letters, digits and '_', starting with a letter.
bool validRobotName(const std::string& name);

}  // namespace walk::server
