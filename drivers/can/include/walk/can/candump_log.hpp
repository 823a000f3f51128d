#pragma once
// candump log files (`candump -l` format, read by can-utils' canplayer, log2asc, log2long):
//   (1436509052.249713) can0 123#DEADBEEF
// one frame a line: timestamp in seconds with 6 decimals, interface name, identifier as 3 hex
// digits (11-bit) or 8 (29-bit), '#', data bytes as hex (R for a remote frame).
#include <cstdio>
#include <string>

#include "walk/can/frame.hpp"

namespace walk::can {

// Formats one line (no newline) into buf (at least 64 bytes); returns its length.
int formatCandumpLine(char* buf, std::size_t size, double t_s, const char* iface, const CanFrame& f);

// Parses one line; throws std::invalid_argument naming the line and what is wrong.
struct CandumpRecord {
  double t_s = 0.0;
  std::string iface;
  CanFrame frame{};
};
CandumpRecord parseCandumpLine(const std::string& line);

// Appends frames to a file; thread-safe per line (stdio locking). No allocation per frame.
class CandumpWriter {
 public:
  explicit CandumpWriter(const std::string& path);  // throws std::runtime_error naming the path
  ~CandumpWriter();
  CandumpWriter(const CandumpWriter&) = delete;
  CandumpWriter& operator=(const CandumpWriter&) = delete;
  void write(double t_s, const char* iface, const CanFrame& f);
  void flush();
  const std::string& path() const { return path_; }
  unsigned long long lines() const { return lines_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  unsigned long long lines_ = 0;
};

}  // namespace walk::can
