#pragma once
// Outputs are never half-written: content goes to a temporary file beside the target,
// which is renamed over it only when complete.

#include <string>

namespace jamvib {

void write_file_atomically(const std::string& path, const std::string& content);

// The file beside `path` with its extension replaced (table.csv -> table.json): where a
// command's JSON summary goes unless asked otherwise.
std::string with_extension(const std::string& path, const std::string& extension);

}  // namespace jamvib
