// candump log lines (candump_log.hpp).
#include "walk/can/candump_log.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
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

std::string rotatedLogPath(const std::string& path, int k) { return path + "." + std::to_string(k); }

CandumpWriter::CandumpWriter(const std::string& path, CandumpLogLimits limits) : path_(path), limits_(limits) {
  if (limits_.keep_files < 0) throw std::invalid_argument("candump log: keep_files " + std::to_string(limits_.keep_files) + " must be >= 0");
  if (!(limits_.max_file_s >= 0.0)) throw std::invalid_argument("candump log: max_file_s must be >= 0");
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("candump log: cannot open " + path + ": " + std::strerror(errno));
  std::uint64_t n = 1024;
  while (n < static_cast<std::uint64_t>(std::max(1, limits_.ring_frames))) n <<= 1;
  ring_ = std::make_unique<Cell[]>(n);
  for (std::uint64_t i = 0; i < n; ++i) ring_[i].seq.store(i, std::memory_order_relaxed);
  mask_ = n - 1;
  thread_ = std::thread([this] { run(); });
}

CandumpWriter::~CandumpWriter() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  if (file_) std::fclose(file_);
}

void CandumpWriter::write(double t_s, const char* iface, const CanFrame& f) {
  if (!recording_.load(std::memory_order_relaxed)) {
    gated_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  // Bounded multi-producer queue (sequence number per cell): claim a cell, fill it, publish it.
  std::uint64_t pos = enqueue_.load(std::memory_order_relaxed);
  Cell* cell = nullptr;
  for (;;) {
    cell = &ring_[pos & mask_];
    const std::uint64_t seq = cell->seq.load(std::memory_order_acquire);
    const auto diff = static_cast<std::int64_t>(seq - pos);
    if (diff == 0) {
      if (enqueue_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) break;
    } else if (diff < 0) {
      dropped_.fetch_add(1, std::memory_order_relaxed);  // full: the writer thread is behind
      return;
    } else {
      pos = enqueue_.load(std::memory_order_relaxed);
    }
  }
  cell->r.t_s = t_s;
  std::strncpy(cell->r.iface, iface, sizeof cell->r.iface - 1);
  cell->r.iface[sizeof cell->r.iface - 1] = '\0';
  cell->r.frame = f;
  cell->seq.store(pos + 1, std::memory_order_release);
}

bool CandumpWriter::pop(Record& r) {
  Cell& cell = ring_[dequeue_ & mask_];
  if (cell.seq.load(std::memory_order_acquire) != dequeue_ + 1) return false;
  r = cell.r;
  cell.seq.store(dequeue_ + mask_ + 1, std::memory_order_release);
  ++dequeue_;
  return true;
}

void CandumpWriter::rotate() {
  std::fclose(file_);
  file_ = nullptr;
  if (limits_.keep_files == 0) {
    std::remove(path_.c_str());
  } else {
    std::remove(rotatedLogPath(path_, limits_.keep_files).c_str());
    for (int k = limits_.keep_files - 1; k >= 1; --k) std::rename(rotatedLogPath(path_, k).c_str(), rotatedLogPath(path_, k + 1).c_str());
    std::rename(path_.c_str(), rotatedLogPath(path_, 1).c_str());
  }
  file_ = std::fopen(path_.c_str(), "w");
  file_bytes_.store(0);
  file_t0_s_ = -1.0;
  rotations_.fetch_add(1);
}

void CandumpWriter::writeLine(const Record& r) {
  if (!file_) return;
  char line[96];
  const int n = formatCandumpLine(line, sizeof line, r.t_s, r.iface, r.frame);
  line[n] = '\n';
  const std::uint64_t len = static_cast<std::uint64_t>(n) + 1;
  // Rotate before a line that would take the file past its size, or past its time span.
  const bool by_size = limits_.max_file_bytes > 0 && file_bytes_.load() > 0 && file_bytes_.load() + len > limits_.max_file_bytes;
  const bool by_time = limits_.max_file_s > 0.0 && file_t0_s_ >= 0.0 && r.t_s - file_t0_s_ >= limits_.max_file_s;
  if (by_size || by_time) rotate();
  if (!file_) return;
  if (file_t0_s_ < 0.0) file_t0_s_ = r.t_s;
  std::fwrite(line, 1, len, file_);
  file_bytes_.fetch_add(len);
  lines_.fetch_add(1);
}

void CandumpWriter::run() {
  Record r;
  for (;;) {
    const bool stopping = stop_.load();
    {
      std::lock_guard<std::mutex> lock(file_mutex_);
      int n = 0;
      while (pop(r)) {
        writeLine(r);
        ++n;
      }
      if (n > 0 && file_) std::fflush(file_);
      consumed_.store(dequeue_, std::memory_order_release);
    }
    if (stopping) return;  // drained after the stop request
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void CandumpWriter::flush() {
  const std::uint64_t target = enqueue_.load();
  while (consumed_.load(std::memory_order_acquire) < target) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::lock_guard<std::mutex> lock(file_mutex_);
  if (file_) std::fflush(file_);
}

}  // namespace walk::can
