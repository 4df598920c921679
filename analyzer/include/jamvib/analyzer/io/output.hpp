#pragma once
// Outputs are never half-written: content goes to a temporary file beside the target,
// which is renamed over it only when complete.

#include <string>
#include <vector>

namespace jamvib {

void write_file_atomically(const std::string& path, const std::string& content);

// Refused before any work starts (UsageError naming both paths): an output that is one of
// the inputs, two outputs of one command that are the same file, and an existing output
// that is not a regular file (a device such as /dev/null or /dev/stdout, a FIFO, a
// directory, a symbolic link). Outputs are written to a temporary file renamed over the
// target, which would replace such a node by a regular file, or the input by the output.
void check_output_paths(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs);

// The file beside `path` with its extension replaced (table.csv -> table.json): where a
// command's JSON summary goes unless asked otherwise.
std::string with_extension(const std::string& path, const std::string& extension);

}  // namespace jamvib
