// explora as a library: `cmake --install` into a temporary prefix, then examples/ configured
// with find_package(explora), built and run against it. Slow (a full configure and build), so
// it is one test.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace fs = std::filesystem;

namespace {

// runs a shell command, its output going to a log file; returns the exit status
int sh(const std::string& command, const fs::path& log) {
  const std::string full = command + " >> '" + log.string() + "' 2>&1";
  const int status = std::system(full.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string tail(const fs::path& log) {
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  return text.size() > 3000 ? text.substr(text.size() - 3000) : text;
}

}  // namespace

TEST(Install, ExamplesBuildAndRunAgainstTheInstalledPackage) {
  const fs::path tmp = fs::temp_directory_path() / ("explora_install_" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  const fs::path log = tmp / "log.txt";
  const fs::path prefix = tmp / "prefix";
  ASSERT_EQ(sh("cmake --install '" EXPLORA_BUILD_DIR "' --prefix '" + prefix.string() + "'", log), 0) << tail(log);
  EXPECT_TRUE(fs::exists(prefix / "include" / "explora" / "trial.h"));
  EXPECT_TRUE(fs::exists(prefix / "lib" / "cmake" / "explora" / "explora-config.cmake") ||
              fs::exists(prefix / "lib64" / "cmake" / "explora" / "explora-config.cmake"));
  const fs::path build = tmp / "build";
  // a sanitized explora links only into sanitized programs: the examples get the same flags
  const std::string sanitizers = EXPLORA_SANITIZER_FLAGS;
  const std::string flags = sanitizers.empty() ? "" : " '-DCMAKE_CXX_FLAGS=" + sanitizers + "' '-DCMAKE_EXE_LINKER_FLAGS=" + sanitizers + "'";
  ASSERT_EQ(sh("cmake -S '" EXPLORA_SOURCE_DIR "/examples' -B '" + build.string() + "' -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH='" +
                   prefix.string() + "' -DCMAKE_CXX_COMPILER='" EXPLORA_CXX_COMPILER "'" + flags,
               log),
            0)
      << tail(log);
  ASSERT_EQ(sh("nice -n 15 cmake --build '" + build.string() + "' -j1", log), 0) << tail(log);
  // the examples run: a trial through the API, and a strategy registered from outside in a campaign
  ASSERT_EQ(sh("'" + (build / "run_trial").string() + "' small", log), 0) << tail(log);
  ASSERT_EQ(sh("'" + (build / "custom_strategy").string() + "' '" + (tmp / "c.db").string() + "'", log), 0) << tail(log);
  const std::string out = tail(log);
  // the strategy's own setting reached it through the campaign's sweep: 12 s at 0.5 s a step
  // (its default, 20 s, would take 40 steps)
  std::smatch steps;
  ASSERT_TRUE(std::regex_search(out, steps, std::regex("turn-in-place finished ([0-9]+) steps"))) << out;
  EXPECT_NEAR(std::stoi(steps[1].str()), 24, 1) << out;
  EXPECT_NE(out.find("nearest-frontier finished"), std::string::npos) << out;
  fs::remove_all(tmp);
}
