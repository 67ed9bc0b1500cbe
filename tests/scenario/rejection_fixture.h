#pragma once
// A test fixture for scenario files that a test breaks in one place: write the text into a scratch
// folder as scenario.yaml, edit a base text, and expect loading to fail with given fragments.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/errors.h"
#include "scenario/scenario.h"
#include "support/scratch_folder.h"

namespace ferry::scenario::testing {

class RejectionFixture : public ::testing::Test {
 protected:
  test::ScratchFolder scratch_;
  const std::filesystem::path& dir_ = scratch_.path();

  std::filesystem::path write(const std::string& text) const {
    const std::filesystem::path path = dir_ / "scenario.yaml";
    std::ofstream(path) << text;
    return path;
  }
  // Replaces the first occurrence of `from` (which must exist) in `text`.
  static std::string edited(std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? text : text.replace(at, from.size(), to);
  }
  // Loading must fail with a message that names scenario.yaml and contains every fragment.
  void expect_rejected(const std::string& text, const std::vector<std::string>& fragments) const {
    try {
      load_scenario(write(text));
      ADD_FAILURE() << "accepted a bad scenario";
    } catch (const InputError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find("scenario.yaml"), std::string::npos) << message;
      for (const std::string& fragment : fragments) EXPECT_NE(message.find(fragment), std::string::npos) << fragment << " in: " << message;
    }
  }
};

}  // namespace ferry::scenario::testing
