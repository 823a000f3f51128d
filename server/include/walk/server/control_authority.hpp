#pragma once
// One commanding client at a time, bound to the DDS identity that took control (docs/DDS.md,
// "Control authority"; with DDS Security the certificate subject, docs/SECURITY.md). A request's identity is the participant of the DDS writer that sent it
// (the participant GUID of the matched publication, from the sample info's publication handle) and the client id it carries; the text of client_id alone never grants control. A client
// takes control explicitly (take control) or with its first commanding request while nobody holds
// it; it keeps control until it releases it or its participant goes away (a writer of it deleted,
// unmatched, or its liveliness lapsed: participantLost()). A refusal names the requesting client
// only: the holder's id is not revealed.
#include <cstdint>
#include <optional>
#include <string>

namespace walk::server {

struct WriterIdentity {
  std::uint64_t participant = 0;  // the writer's participant (its GUID, numbered by the server; 0: not known)
  std::uint64_t publication = 0;  // instance handle of the writer
  // With DDS Security: the participant's authenticated identity (certificate subject,
  // identity_check.hpp); control is then bound to it instead of the participant. Empty: no security.
  std::string identity;
};

class ControlAuthority {
 public:
  // A commanding request from client_id through `writer`: std::nullopt when it may command
  // (taking control when free), else the reason.
  std::optional<std::string> authorize(const std::string& client_id, const WriterIdentity& writer);
  std::optional<std::string> take(const std::string& client_id, const WriterIdentity& writer);
  std::optional<std::string> release(const std::string& client_id, const WriterIdentity& writer);
  // The participant went away: releases control when it held it. True when released.
  bool participantLost(std::uint64_t participant);

  bool held() const { return holder_.participant != 0; }
  const std::string& holder() const { return holder_id_; }
  // The authenticated identity holding control ("" when free or without security).
  const std::string& holderIdentity() const { return holder_.identity; }
  const WriterIdentity& holderWriter() const { return holder_; }

 private:
  bool isHolder(const std::string& client_id, const WriterIdentity& writer) const {
    if (!held() || client_id != holder_id_) return false;
    if (!holder_.identity.empty()) return writer.identity == holder_.identity;
    return writer.participant == holder_.participant;
  }
  // " (identity '<subject>')" with security, "" without (the holder's client id is never revealed).
  std::string heldBy() const { return holder_.identity.empty() ? std::string() : " (identity '" + holder_.identity + "')"; }
  std::string holder_id_;
  WriterIdentity holder_;
};

}  // namespace walk::server
