#pragma once
// candump log files (`candump -l` format, read by can-utils' canplayer, log2asc, log2long):
//   (1436509052.249713) can0 123#DEADBEEF
// one frame a line: timestamp in seconds with 6 decimals, interface name, identifier as 3 hex
// digits (11-bit) or 8 (29-bit), '#', data bytes as hex (R for a remote frame).
// Read back by can-utils (log2asc -I FILE, canplayer -I FILE) and python-can (CanutilsLogReader).
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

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

// Size limits of a candump log (CAN configuration `log:`, walk-server --can-log-*): the file is
// rotated as logrotate does it (PATH -> PATH.1 -> PATH.2 ..., the oldest beyond keep_files
// deleted) when it reaches max_file_bytes or holds max_file_s of frames; the disk budget is then
// (keep_files + 1) x max_file_bytes. 0 = no limit of that kind.
struct CandumpLogLimits {
  std::uint64_t max_file_bytes = 0;
  double max_file_s = 0.0;
  int keep_files = 5;               // rotated files kept beside the one being written
  bool only_while_walking = false;  // the owner gates recording (CandumpWriter::setRecording)
  int ring_frames = 1 << 16;        // frames the ring holds for the writer thread
  std::uint64_t budgetBytes() const { return max_file_bytes * static_cast<std::uint64_t>(keep_files + 1); }
};

// The name of rotated file k (1 = the newest rotated): "PATH.k".
std::string rotatedLogPath(const std::string& path, int k);

// Writes frames to a candump file from a writer thread: write() copies the frame into a
// preallocated ring (lock-free, any number of producer threads, no allocation, no system call)
// and returns; the writer thread formats the lines, writes and rotates the files. A frame that
// finds the ring full is dropped and counted (dropped()). While recording is off (setRecording)
// write() returns at once (the frames are not logged; gated() counts them).
class CandumpWriter {
 public:
  // Opens (truncates) PATH; throws std::runtime_error naming the path.
  explicit CandumpWriter(const std::string& path, CandumpLogLimits limits = {});
  ~CandumpWriter();  // writes what the ring holds, then closes
  CandumpWriter(const CandumpWriter&) = delete;
  CandumpWriter& operator=(const CandumpWriter&) = delete;
  void write(double t_s, const char* iface, const CanFrame& f);
  // Waits until every frame written before the call is in the file (not for the control loop).
  void flush();
  void setRecording(bool on) { recording_.store(on, std::memory_order_relaxed); }
  bool recording() const { return recording_.load(std::memory_order_relaxed); }
  const std::string& path() const { return path_; }
  const CandumpLogLimits& limits() const { return limits_; }
  unsigned long long lines() const { return lines_.load(); }          // written to files
  unsigned long long dropped() const { return dropped_.load(); }      // ring full
  unsigned long long gated() const { return gated_.load(); }          // recording off
  unsigned long long rotations() const { return rotations_.load(); }
  std::uint64_t fileBytes() const { return file_bytes_.load(); }      // of the file being written

 private:
  struct Record {
    double t_s;
    char iface[16];
    CanFrame frame;
  };
  struct Cell {
    std::atomic<std::uint64_t> seq;
    Record r;
  };
  void run();
  bool pop(Record& r);
  void writeLine(const Record& r);
  void rotate();

  std::string path_;
  CandumpLogLimits limits_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<Cell[]> ring_;
  std::uint64_t mask_ = 0;
  std::atomic<std::uint64_t> enqueue_{0};
  std::uint64_t dequeue_ = 0;  // writer thread only
  std::atomic<std::uint64_t> consumed_{0};
  std::atomic<bool> recording_{true}, stop_{false};
  std::atomic<unsigned long long> lines_{0}, dropped_{0}, gated_{0}, rotations_{0};
  std::atomic<std::uint64_t> file_bytes_{0};
  double file_t0_s_ = -1.0;
  std::mutex file_mutex_;  // writer thread vs flush()
  std::thread thread_;
};

}  // namespace walk::can
