// The candump log's size limits (candump_log.hpp): rotation by size and by time, keep N files,
// recording gated off, the writer thread behind a lock-free ring; the files read back by can-utils
// (log2asc) and python-can (CanutilsLogReader, Debian's python3-can).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "walk/can/candump_log.hpp"
#include "walk/can/can_config.hpp"

namespace walk::can {
namespace {

namespace fs = std::filesystem;

std::string tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("walk_candump_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::vector<std::string> readLines(const std::string& path) {
  std::vector<std::string> out;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

CanFrame frameNo(int i) {
  CanFrame f{};
  f.can_id = 0x180 + static_cast<canid_t>(1 + i % 12);
  f.len = 8;
  for (int b = 0; b < 8; ++b) f.data[b] = static_cast<std::uint8_t>((i >> (8 * (b % 4))) + b);
  return f;
}

// Writes n frames 1 ms apart on three buses.
void writeFrames(CandumpWriter& w, int n, double t0 = 1766400000.0) {
  static const char* buses[] = {"left_leg", "right_leg", "upper_body"};
  for (int i = 0; i < n; ++i) w.write(t0 + 1e-3 * i, buses[i % 3], frameNo(i));
}

std::string run(const std::string& cmd, int* status) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) {
    *status = -1;
    return out;
  }
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  *status = pclose(p);
  return out;
}

// Debian's interpreter (python3-can is a Debian package; a python3 earlier on PATH may lack it).
std::string python() { return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3"; }

bool haveCommand(const std::string& name) {
  int st = 0;
  run("command -v " + name + " >/dev/null 2>&1", &st);
  return st == 0;
}

TEST(CandumpLog, RotatesBySizeAndKeepsNFiles) {
  const std::string dir = tempDir("size");
  const std::string path = dir + "/bus.log";
  CandumpLogLimits lim;
  lim.max_file_bytes = 4096;
  lim.keep_files = 2;
  {
    CandumpWriter w(path, lim);
    writeFrames(w, 1000);  // about 50 bytes a line: 50 kB, about 12 files' worth
    w.flush();
    EXPECT_EQ(w.lines(), 1000u);
    EXPECT_EQ(w.dropped(), 0u);
    EXPECT_GE(w.rotations(), 10u);
  }
  EXPECT_TRUE(fs::exists(path));
  EXPECT_TRUE(fs::exists(rotatedLogPath(path, 1)));
  EXPECT_TRUE(fs::exists(rotatedLogPath(path, 2)));
  EXPECT_FALSE(fs::exists(rotatedLogPath(path, 3))) << "keep_files 2: the oldest are deleted";
  std::uintmax_t total = 0;
  for (const std::string& p : {rotatedLogPath(path, 2), rotatedLogPath(path, 1), path}) {
    EXPECT_LE(fs::file_size(p), 4096u) << p;
    total += fs::file_size(p);
  }
  EXPECT_LE(total, lim.budgetBytes());
  // The kept files are the newest frames, in order, ending with the last one written.
  std::vector<CandumpRecord> recs;
  for (const std::string& p : {rotatedLogPath(path, 2), rotatedLogPath(path, 1), path})
    for (const std::string& l : readLines(p)) recs.push_back(parseCandumpLine(l));
  ASSERT_GT(recs.size(), 100u);
  const int first = 1000 - static_cast<int>(recs.size());
  for (std::size_t k = 0; k < recs.size(); ++k) {
    const CanFrame f = frameNo(first + static_cast<int>(k));
    ASSERT_EQ(recs[k].frame.can_id, f.can_id) << k;
    ASSERT_EQ(0, std::memcmp(recs[k].frame.data, f.data, 8)) << k;
  }
  fs::remove_all(dir);
}

TEST(CandumpLog, RotatesByTimeSpan) {
  const std::string dir = tempDir("time");
  const std::string path = dir + "/bus.log";
  CandumpLogLimits lim;
  lim.max_file_s = 1.0;
  lim.keep_files = 10;
  {
    CandumpWriter w(path, lim);
    writeFrames(w, 3500);  // 3.5 s of frames
    w.flush();
    EXPECT_EQ(w.rotations(), 3u);
  }
  for (int k = 1; k <= 3; ++k) EXPECT_EQ(readLines(rotatedLogPath(path, k)).size(), 1000u) << k;
  EXPECT_EQ(readLines(path).size(), 500u);
  fs::remove_all(dir);
}

TEST(CandumpLog, RecordingOffLogsNothing) {
  const std::string dir = tempDir("gate");
  const std::string path = dir + "/bus.log";
  CandumpWriter w(path);
  w.setRecording(false);
  writeFrames(w, 100);
  w.setRecording(true);
  writeFrames(w, 10);
  w.flush();
  EXPECT_EQ(w.gated(), 100u);
  EXPECT_EQ(w.lines(), 10u);
  EXPECT_EQ(readLines(path).size(), 10u);
  fs::remove_all(dir);
}

TEST(CandumpLog, ConfigurationLimitsAreParsedAndChecked) {
  const std::string base = "buses: [{name: b, joints: [{joint: j, node: 1}]}]\n";
  const CanConfig c = parseCanConfig(base + "log: {max_file_bytes: 1000000, max_file_s: 60, keep_files: 3, only_while_walking: true}\n");
  EXPECT_EQ(c.log.max_file_bytes, 1000000u);
  EXPECT_DOUBLE_EQ(c.log.max_file_s, 60.0);
  EXPECT_EQ(c.log.keep_files, 3);
  EXPECT_TRUE(c.log.only_while_walking);
  EXPECT_EQ(c.log.budgetBytes(), 4000000u);
  try {
    parseCanConfig(base + "log: {max_file_bytes: 10}\n");
    FAIL() << "a 10-byte file accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("log.max_file_bytes"), std::string::npos) << e.what();
  }
  try {
    parseCanConfig(base + "log: {keep: 3}\n");
    FAIL() << "an unknown field accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("log.keep"), std::string::npos) << e.what();
  }
}

// Rotated files read back by can-utils' log2asc and python-can's CanutilsLogReader.
TEST(CandumpLog, RotatedFilesReadBackByLog2ascAndPythonCan) {
  const std::string dir = tempDir("readback");
  const std::string path = dir + "/bus.log";
  CandumpLogLimits lim;
  lim.max_file_bytes = 8192;
  lim.keep_files = 3;
  {
    CandumpWriter w(path, lim);
    writeFrames(w, 600);
  }
  const std::vector<std::string> files = {rotatedLogPath(path, 3), rotatedLogPath(path, 2), rotatedLogPath(path, 1), path};
  std::size_t lines = 0;
  for (const std::string& f : files) {
    ASSERT_TRUE(fs::exists(f)) << f;
    lines += readLines(f).size();
  }
  if (!haveCommand("log2asc")) {
    ADD_FAILURE() << "log2asc not found: install Debian's can-utils (setup.sh lists it)";
  } else {
    for (const std::string& f : files) {
      int st = 0;
      const std::string asc = f + ".asc";
      run("log2asc -I " + f + " -O " + asc + " left_leg right_leg upper_body 2>&1", &st);
      ASSERT_EQ(st, 0) << "log2asc -I " << f;
      // One ASC line per frame: "   <t> <channel>  <id>  Rx   d 8 <bytes>" after the header.
      std::size_t frames = 0;
      for (const std::string& l : readLines(asc)) frames += l.find(" Rx ") != std::string::npos;
      EXPECT_EQ(frames, readLines(f).size()) << asc;
    }
  }
  int st = 0;
  const std::string py =
      python() + " -c \"import sys, can\n"
      "n = 0\n"
      "for f in sys.argv[1:]:\n"
      "    for m in can.CanutilsLogReader(f):\n"
      "        assert m.dlc == 8 and 0x181 <= m.arbitration_id <= 0x18C, m\n"
      "        assert m.channel in ('left_leg', 'right_leg', 'upper_body'), m.channel\n"
      "        n += 1\n"
      "print(n)\" ";
  std::string args;
  for (const std::string& f : files) args += " " + f;
  const std::string have = run(python() + " -c 'import can' 2>&1", &st);
  if (st != 0) {
    ADD_FAILURE() << "python-can not importable (" << have << "): install Debian's python3-can (setup.sh lists it)";
  } else {
    const std::string out = run(py + args + " 2>&1", &st);
    ASSERT_EQ(st, 0) << out;
    EXPECT_EQ(std::stoul(out), lines) << "CanutilsLogReader read every frame of the rotated files";
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace walk::can
