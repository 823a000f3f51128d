#pragma once
// One commanding client at a time. A client takes control explicitly (take control) or with its
// first commanding request while nobody holds it; it keeps control until it releases it or the DDS
// writer it commanded through goes away (deleted, or its liveliness lapsed: writerLost()).
// Another client's commanding requests are refused with a reason naming the holder.
#include <cstdint>
#include <optional>
#include <string>

namespace walk::server {

class ControlAuthority {
 public:
  // A commanding request from client_id through writer `publication_handle`: std::nullopt when it
  // may command (taking control when free), else the reason.
  std::optional<std::string> authorize(const std::string& client_id, std::uint64_t publication_handle);
  std::optional<std::string> take(const std::string& client_id, std::uint64_t publication_handle);
  std::optional<std::string> release(const std::string& client_id);
  // The writer went away: releases control when it was the holder's. True when released.
  bool writerLost(std::uint64_t publication_handle);

  bool held() const { return !holder_.empty(); }
  const std::string& holder() const { return holder_; }
  std::uint64_t holderHandle() const { return holder_handle_; }

 private:
  std::string holder_;
  std::uint64_t holder_handle_ = 0;
};

}  // namespace walk::server
