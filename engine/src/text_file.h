// A whole file's bytes, for the readers of user files. Private.
#pragma once

#include <string>

namespace explora {

/// Throws InputError naming the file when it cannot be read.
std::string read_text_file(const std::string& path);

}  // namespace explora
