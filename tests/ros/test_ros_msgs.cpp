// The ROS 2 interface package ros/walk (docs/DDS.md, "ROS 2") describes the same DDS types as
// server/idl/walk_msgs.idl, field by field: walk/msg/X.msg is walk::msg::dds_::X_ with the same
// fields in the same order, each of the type ROS 2's IDL generator makes of it (float64 = double,
// uint64 = unsigned long long, int32 = long, uint8 = uint8, bool = boolean, T[] = sequence<T>,
// T[N] = T name[N], a nested X = X_). Constants (NAME=value) are not fields.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Field {
  std::string type, name;
  bool operator==(const Field& o) const { return type == o.type && name == o.name; }
};
using Types = std::map<std::string, std::vector<Field>>;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string stripComment(const std::string& line, const std::string& marker) {
  const auto at = line.find(marker);
  return at == std::string::npos ? line : line.substr(0, at);
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// An IDL type in the ROS 2 spelling.
std::string rosTypeOfIdl(const std::string& t) {
  static const std::map<std::string, std::string> basic = {
      {"double", "float64"}, {"float", "float32"},        {"string", "string"}, {"unsigned long long", "uint64"},
      {"long long", "int64"}, {"unsigned long", "uint32"}, {"long", "int32"},     {"unsigned short", "uint16"},
      {"short", "int16"},     {"uint8", "uint8"},          {"octet", "byte"},     {"boolean", "bool"},
      {"int8", "int8"},       {"int32", "int32"},          {"uint32", "uint32"},  {"int64", "int64"},
      {"uint64", "uint64"}};
  if (auto it = basic.find(t); it != basic.end()) return it->second;
  if (!t.empty() && t.back() == '_') return t.substr(0, t.size() - 1);  // a nested walk::msg::dds_ type
  return "?" + t;
}

Types parseIdl(const std::string& text) {
  Types types;
  std::istringstream in(text);
  std::string line, current;
  const std::regex open(R"(^struct (\w+)_ \{$)");
  const std::regex field(R"(^(sequence<(\w+)>|unsigned long long|unsigned long|long long|\w+) (\w+)(\[(\d+)\])?;$)");
  std::smatch m;
  while (std::getline(in, line)) {
    line = trim(stripComment(line, "//"));
    if (line.empty()) continue;
    if (std::regex_match(line, m, open)) {
      current = m[1];
      types[current];
    } else if (line == "};") {
      current.clear();
    } else if (!current.empty() && std::regex_match(line, m, field)) {
      std::string type = m[2].matched ? rosTypeOfIdl(m[2]) + "[]" : rosTypeOfIdl(m[1]);
      if (m[5].matched) type += "[" + std::string(m[5]) + "]";
      types[current].push_back({type, m[3]});
    } else if (!current.empty()) {
      types[current].push_back({"?unparsed", line});
    }
  }
  return types;
}

std::vector<Field> parseMsg(const std::string& text) {
  std::vector<Field> fields;
  std::istringstream in(text);
  std::string line;
  const std::regex field(R"(^([A-Za-z_][\w/]*(\[\d*\])?) ([a-z][a-z0-9_]*)$)");
  std::smatch m;
  while (std::getline(in, line)) {
    line = trim(stripComment(line, "#"));
    if (line.empty() || line.find('=') != std::string::npos) continue;  // comments, constants
    if (std::regex_match(line, m, field)) fields.push_back({m[1], m[3]});
    else fields.push_back({"?unparsed", line});
  }
  return fields;
}

const fs::path kRoot = WALK_SOURCE_DIR;

TEST(RosInterface, MsgFilesAndIdlDescribeTheSameTypesFieldByField) {
  const Types idl = parseIdl(slurp(kRoot / "server/idl/walk_msgs.idl"));
  ASSERT_GE(idl.size(), 16u) << "types found in walk_msgs.idl";
  std::map<std::string, std::vector<Field>> msgs;
  for (const auto& e : fs::directory_iterator(kRoot / "ros/walk/msg"))
    if (e.path().extension() == ".msg") msgs[e.path().stem().string()] = parseMsg(slurp(e.path()));
  for (const auto& [name, fields] : idl) {
    ASSERT_TRUE(msgs.count(name)) << "walk::msg::dds_::" << name << "_ has no ros/walk/msg/" << name << ".msg";
    const auto& msg = msgs.at(name);
    ASSERT_EQ(msg.size(), fields.size()) << name << ": field count of the .msg and the IDL";
    for (std::size_t i = 0; i < fields.size(); ++i) {
      EXPECT_EQ(msg[i].name, fields[i].name) << name << " field " << i;
      EXPECT_EQ(msg[i].type, fields[i].type) << name << "." << fields[i].name;
    }
  }
  for (const auto& [name, fields] : msgs) EXPECT_TRUE(idl.count(name)) << name << ".msg has no type in walk_msgs.idl";
}

TEST(RosInterface, PackageBuildsEveryMsgFile) {
  const std::string cmake = slurp(kRoot / "ros/walk/CMakeLists.txt");
  const std::string package = slurp(kRoot / "ros/walk/package.xml");
  EXPECT_NE(package.find("<name>walk</name>"), std::string::npos) << "the package must be 'walk': its types are walk::msg::...";
  EXPECT_NE(package.find("rosidl_interface_packages"), std::string::npos);
  for (const auto& e : fs::directory_iterator(kRoot / "ros/walk/msg")) {
    if (e.path().extension() != ".msg") continue;
    EXPECT_NE(cmake.find("msg/" + e.path().filename().string()), std::string::npos)
        << e.path().filename() << " is not in rosidl_generate_interfaces";
  }
}

// The parser itself: a type mismatch is seen.
TEST(RosInterface, ParserSeesAMismatch) {
  const Types idl = parseIdl("struct A_ {\n  double x[3];\n  sequence<B_> b;\n  uint8 k;  // c\n};\n");
  ASSERT_EQ(idl.at("A").size(), 3u);
  EXPECT_EQ(idl.at("A")[0], (Field{"float64[3]", "x"}));
  EXPECT_EQ(idl.at("A")[1], (Field{"B[]", "b"}));
  const auto msg = parseMsg("# A\nfloat32[3] x\nB[] b\nuint8 k  # c\nuint8 K=1\n");
  ASSERT_EQ(msg.size(), 3u);
  EXPECT_FALSE(msg[0] == idl.at("A")[0]);
  EXPECT_TRUE(msg[1] == idl.at("A")[1]);
}

}  // namespace
