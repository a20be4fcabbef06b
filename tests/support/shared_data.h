// The data of ../shared/data (real maps, the MRCLAM dataset) for the tests that read it: where
// it is absent such a test skips and says why, but under CI=true, where it is always there, its
// absence fails the test, so that a lost data folder never passes CI as a row of skips.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string_view>

namespace explora::testing {

inline std::filesystem::path shared_data_dir() {
  return std::filesystem::path(EXPLORA_SOURCE_DIR) / ".." / "shared" / "data";
}

inline bool running_in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string_view(ci) == "true";
}

}  // namespace explora::testing

// skips (or, under CI=true, fails) the calling test, and returns from the calling function, when
// `present` is false; `message` says what is missing and where it was looked for
#define EXPLORA_REQUIRE_SHARED_DATA(present, message)                                      \
  do {                                                                                     \
    if (!(present)) {                                                                      \
      if (::explora::testing::running_in_ci())                                             \
        FAIL() << message << " (CI=true: ../shared/data is always there in CI)";           \
      else                                                                                 \
        GTEST_SKIP() << message;                                                           \
    }                                                                                      \
  } while (0)
