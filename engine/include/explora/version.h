// Which build of explora wrote a trial (trials.code_version, `explora --version`).
#pragma once

#include <string>

namespace explora {

/// The project version plus, when built from a git checkout, the commit: "0.1.0+g1a2b3c4d5e6f",
/// with ".dirty" when tracked files differed from it. Two trials with the same id but different
/// code versions may differ (the trial id covers scenario, configuration and seed, not the code).
std::string code_version();

}  // namespace explora
