// The catalogue of broken inputs (tests/bad_inputs/catalogue.txt): every case makes `ferry` exit
// with code 2 and the exact error line the catalogue states, and leaves no file behind.
#include <gtest/gtest.h>


#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support.h"

namespace {
using ferry::test::run_ferry;
using ferry::test::slurp;
namespace fs = std::filesystem;

const fs::path kCatalogueDir = fs::path(FERRY_SOURCE_DIR) / "tests" / "bad_inputs";

struct Case {
  std::string name;
  std::vector<std::string> args;  // after substitution of {in}, {out} and {file:NAME}
  int exit_code = 2;
  std::string error;  // the exact first line of stderr, with {in} substituted
  int line = 0;
  bool needs_rendering = false;  // "needs: rendering": skipped in a build without rendering
};

std::string substitute(std::string text, const fs::path& out_dir) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"{in}", kCatalogueDir.string()},
                                   {"{out}", out_dir.string()},
                                   {"{src}", std::string(FERRY_SOURCE_DIR)}}) {
    for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size())) text.replace(at, key.size(), value);
  }
  return text;
}

std::vector<Case> read_catalogue(const fs::path& out_dir) {
  std::vector<Case> cases;
  std::ifstream in(kCatalogueDir / "catalogue.txt");
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    if (line.front() == '[' && line.back() == ']') {
      cases.push_back({line.substr(1, line.size() - 2), {}, 2, "", number, false});
    } else if (line.rfind("run: ", 0) == 0) {
      std::istringstream words(line.substr(5));
      for (std::string word; words >> word;) {
        if (word.rfind("{file:", 0) == 0) word = slurp(kCatalogueDir / word.substr(6, word.size() - 7));
        cases.back().args.push_back(substitute(word, out_dir));
      }
    } else if (line.rfind("exit: ", 0) == 0) {
      cases.back().exit_code = std::stoi(line.substr(6));
    } else if (line.rfind("error: ", 0) == 0) {
      cases.back().error = substitute(line.substr(7), out_dir);
    } else if (line == "needs: rendering") {
      cases.back().needs_rendering = true;
    } else {
      ADD_FAILURE() << "catalogue.txt:" << number << ": cannot read '" << line << "'";
    }
  }
  return cases;
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) names.insert(entry.path().string());
  return names;
}

TEST(BadInputs, CatalogueHasAtLeastAHundredCases) {
  const std::vector<Case> cases = read_catalogue("/tmp");
  EXPECT_GE(cases.size(), 100u);
  std::set<std::string> names;
  for (const Case& c : cases) {
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate case " << c.name;
    EXPECT_FALSE(c.args.empty()) << c.name;
    EXPECT_FALSE(c.error.empty()) << c.name;
  }
}

TEST(BadInputs, EveryCaseFailsCleanlyWithItsExactError) {
  const ferry::test::ScratchFolder scratch;
  const fs::path& work = scratch.path();
  const fs::path cwd = work / "cwd", out = work / "out";
  const std::set<std::string> catalogue_before = listing(kCatalogueDir);
  for (const Case& c : read_catalogue(out)) {
#ifndef FERRY_WITH_RENDERING
    if (c.needs_rendering) continue;
#endif
    fs::remove_all(work);
    fs::create_directories(cwd);
    fs::create_directories(out);
    const ferry::test::ProcessResult result = run_ferry(c.args, cwd);
    const int code = result.exit_code;
    const std::string& err = result.err;
    const std::string first_line = err.substr(0, err.find('\n'));
    EXPECT_EQ(code, c.exit_code) << "[" << c.name << "] (catalogue.txt:" << c.line << ") stderr: " << err;
    EXPECT_EQ(first_line, c.error) << "[" << c.name << "] (catalogue.txt:" << c.line << ")";
    EXPECT_TRUE(fs::is_empty(cwd)) << "[" << c.name << "] left files in the working folder";
    EXPECT_TRUE(fs::is_empty(out)) << "[" << c.name << "] left files in the output folder";
  }
  EXPECT_EQ(listing(kCatalogueDir), catalogue_before) << "a case wrote into tests/bad_inputs";
}

}  // namespace
