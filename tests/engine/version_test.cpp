// The code version recorded with every trial (version.h): the project version, plus the commit
// when the build comes from a git checkout.
#include "explora/version.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

namespace explora {
namespace {

TEST(CodeVersion, IsTheProjectVersionAndTheCommitOfAGitCheckout) {
  const std::string version = code_version();
  EXPECT_TRUE(std::regex_match(version, std::regex(R"(\d+\.\d+\.\d+(\+g[0-9a-f]{12}(\.dirty)?)?)"))) << version;
  if (std::filesystem::exists(std::filesystem::path(EXPLORA_SOURCE_DIR) / ".git")) {
    EXPECT_NE(version.find("+g"), std::string::npos) << version << ": built from a git checkout, so it names the commit";
  }
}

}  // namespace
}  // namespace explora
