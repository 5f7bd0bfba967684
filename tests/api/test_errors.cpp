// docs/exit-codes.md against the library: every error kind's name and code
// appear in the table as exit_code and kind_name give them.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "cutfold/error.hpp"

using namespace cutfold;

TEST(Errors, TheExitCodeTableIsTheLibrarys) {
  std::ifstream in(std::string(CUTFOLD_SOURCE_DIR) + "/docs/exit-codes.md");
  ASSERT_TRUE(in) << "docs/exit-codes.md";
  std::map<std::string, int> table;  // kind -> code, from "| code | kind | ... |"
  for (std::string line; std::getline(in, line);) {
    if (line.size() < 2 || line[0] != '|' || line.find("---") != std::string::npos) continue;
    std::istringstream cells(line.substr(1));
    std::string code, kind;
    std::getline(cells, code, '|');
    std::getline(cells, kind, '|');
    auto trim = [](std::string s) {
      s.erase(0, s.find_first_not_of(' '));
      s.erase(s.find_last_not_of(' ') + 1);
      return s;
    };
    code = trim(code);
    kind = trim(kind);
    if (code == "code" || kind.empty()) continue;
    table[kind] = std::stoi(code);
  }
  const ErrorKind kinds[] = {ErrorKind::Io,           ErrorKind::Parse,        ErrorKind::NonFinite,
                             ErrorKind::BadIndex,     ErrorKind::DegenerateFace, ErrorKind::NotManifold,
                             ErrorKind::NonOrientable, ErrorKind::HasBoundary,  ErrorKind::NotConnected,
                             ErrorKind::Empty,        ErrorKind::Unsupported,  ErrorKind::NotCertified,
                             ErrorKind::Internal};
  for (ErrorKind k : kinds) {
    const auto it = table.find(kind_name(k));
    ASSERT_NE(it, table.end()) << kind_name(k) << " is not in docs/exit-codes.md";
    EXPECT_EQ(it->second, exit_code(k)) << kind_name(k);
  }
  // The command's own: usage 2, out-of-memory 9.
  EXPECT_EQ(table.at("usage"), 2);
  EXPECT_EQ(table.at("out-of-memory"), 9);
}
