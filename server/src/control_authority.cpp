#include "walk/server/control_authority.hpp"

namespace walk::server {

std::optional<std::string> ControlAuthority::authorize(const std::string& client_id, std::uint64_t handle) {
  if (holder_.empty()) return take(client_id, handle);
  if (holder_ == client_id) {
    holder_handle_ = handle;  // the holder's latest writer keeps its control alive
    return std::nullopt;
  }
  return "client '" + client_id + "' is not in control: client '" + holder_ +
         "' holds control until it releases it or its writer goes away";
}

std::optional<std::string> ControlAuthority::take(const std::string& client_id, std::uint64_t handle) {
  if (!holder_.empty() && holder_ != client_id)
    return "take control refused for client '" + client_id + "': client '" + holder_ + "' holds control";
  holder_ = client_id;
  holder_handle_ = handle;
  return std::nullopt;
}

std::optional<std::string> ControlAuthority::release(const std::string& client_id) {
  if (holder_.empty()) return "release control refused for client '" + client_id + "': nobody holds control";
  if (holder_ != client_id)
    return "release control refused for client '" + client_id + "': client '" + holder_ + "' holds control";
  holder_.clear();
  holder_handle_ = 0;
  return std::nullopt;
}

bool ControlAuthority::writerLost(std::uint64_t handle) {
  if (holder_.empty() || handle != holder_handle_) return false;
  holder_.clear();
  holder_handle_ = 0;
  return true;
}

}  // namespace walk::server
