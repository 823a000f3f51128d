#include "walk/server/control_authority.hpp"

namespace walk::server {

std::optional<std::string> ControlAuthority::authorize(const std::string& client_id, const WriterIdentity& writer) {
  if (!held()) return take(client_id, writer);
  if (isHolder(client_id, writer)) {
    holder_.publication = writer.publication;  // the holder's latest writer (watched by the server)
    holder_.participant = writer.participant;
    return std::nullopt;
  }
  return "client '" + client_id + "' is not in control: another client" + heldBy() +
         " holds control until it releases it or its writers go away";
}

std::optional<std::string> ControlAuthority::take(const std::string& client_id, const WriterIdentity& writer) {
  if (writer.participant == 0) return "take control refused for client '" + client_id + "': its DDS writer is not known";
  if (held() && !isHolder(client_id, writer))
    return "take control refused for client '" + client_id + "': another client" + heldBy() + " holds control";
  holder_id_ = client_id;
  holder_ = writer;
  return std::nullopt;
}

std::optional<std::string> ControlAuthority::release(const std::string& client_id, const WriterIdentity& writer) {
  if (!held()) return "release control refused for client '" + client_id + "': nobody holds control";
  if (!isHolder(client_id, writer))
    return "release control refused for client '" + client_id + "': it does not hold control (another client does)";
  holder_id_.clear();
  holder_ = {};
  return std::nullopt;
}

bool ControlAuthority::participantLost(std::uint64_t participant) {
  if (!held() || participant != holder_.participant) return false;
  holder_id_.clear();
  holder_ = {};
  return true;
}

}  // namespace walk::server
