// candump log lines (candump_log.hpp).
#include "walk/can/candump_log.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace walk::can {

int formatCandumpLine(char* buf, std::size_t size, double t_s, const char* iface, const CanFrame& f) {
  long long sec = static_cast<long long>(t_s);
  long long usec = static_cast<long long>((t_s - static_cast<double>(sec)) * 1e6 + 0.5);
  if (usec >= 1000000) {
    ++sec;
    usec -= 1000000;
  }
  int n;
  if (f.can_id & CAN_EFF_FLAG) n = std::snprintf(buf, size, "(%lld.%06lld) %s %08X#", sec, usec, iface, f.can_id & CAN_EFF_MASK);
  else n = std::snprintf(buf, size, "(%lld.%06lld) %s %03X#", sec, usec, iface, f.can_id & CAN_SFF_MASK);
  if (f.can_id & CAN_RTR_FLAG) {
    n += std::snprintf(buf + n, size - static_cast<std::size_t>(n), "R");
    return n;
  }
  static const char* hex = "0123456789ABCDEF";
  for (int i = 0; i < f.len && i < 8 && static_cast<std::size_t>(n + 2) < size; ++i) {
    buf[n++] = hex[f.data[i] >> 4];
    buf[n++] = hex[f.data[i] & 0xF];
  }
  buf[n] = '\0';
  return n;
}

CandumpRecord parseCandumpLine(const std::string& line) {
  auto bad = [&](const char* what) { return std::invalid_argument(std::string("candump line '") + line + "': " + what); };
  CandumpRecord r;
  std::memset(&r.frame, 0, sizeof r.frame);
  if (line.size() < 4 || line[0] != '(') throw bad("does not start with '(timestamp)'");
  const std::size_t close = line.find(')');
  if (close == std::string::npos) throw bad("no ')' after the timestamp");
  char* end = nullptr;
  r.t_s = std::strtod(line.c_str() + 1, &end);
  if (end != line.c_str() + close) throw bad("timestamp is not a number");
  const std::size_t if_begin = line.find_first_not_of(' ', close + 1);
  const std::size_t if_end = line.find(' ', if_begin);
  if (if_begin == std::string::npos || if_end == std::string::npos) throw bad("no interface name");
  r.iface = line.substr(if_begin, if_end - if_begin);
  const std::size_t id_begin = if_end + 1;
  const std::size_t hash = line.find('#', id_begin);
  if (hash == std::string::npos) throw bad("no '#' between identifier and data");
  const std::string id_text = line.substr(id_begin, hash - id_begin);
  if (id_text.empty() || id_text.size() > 8 || id_text.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) throw bad("identifier is not hex");
  const unsigned long id = std::strtoul(id_text.c_str(), nullptr, 16);
  r.frame.can_id = static_cast<canid_t>(id_text.size() > 3 ? (id | CAN_EFF_FLAG) : id);
  std::string data = line.substr(hash + 1);
  while (!data.empty() && (data.back() == '\r' || data.back() == '\n' || data.back() == ' ')) data.pop_back();
  if (data == "R") {
    r.frame.can_id |= CAN_RTR_FLAG;
    return r;
  }
  if (data.size() % 2 != 0 || data.size() > 16 || data.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) throw bad("data is not 0..8 hex bytes");
  r.frame.len = static_cast<std::uint8_t>(data.size() / 2);
  for (std::size_t i = 0; i < data.size() / 2; ++i) r.frame.data[i] = static_cast<std::uint8_t>(std::strtoul(data.substr(2 * i, 2).c_str(), nullptr, 16));
  return r;
}

CandumpWriter::CandumpWriter(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("candump log: cannot open " + path + ": " + std::strerror(errno));
}

CandumpWriter::~CandumpWriter() {
  if (file_) std::fclose(file_);
}

void CandumpWriter::write(double t_s, const char* iface, const CanFrame& f) {
  char line[96];
  const int n = formatCandumpLine(line, sizeof line, t_s, iface, f);
  line[n] = '\n';
  std::fwrite(line, 1, static_cast<std::size_t>(n) + 1, file_);
  ++lines_;
}

void CandumpWriter::flush() { std::fflush(file_); }

}  // namespace walk::can
