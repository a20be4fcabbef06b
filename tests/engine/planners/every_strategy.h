// The seven strategies as a gtest parameter, for the tests that every strategy must pass.
#pragma once

#include <gtest/gtest.h>

#include <string>

namespace explora::testing {

inline auto every_strategy() {
  return ::testing::Values("nearest-frontier", "cost-utility", "reactive", "coordinated", "market", "integrated",
                           "hybrid");
}

// gtest's test names allow no '-'
struct StrategyTestName {
  template <class Info> std::string operator()(const Info& info) const {
    std::string name = info.param;
    std::erase(name, '-');
    return name;
  }
};

}  // namespace explora::testing
