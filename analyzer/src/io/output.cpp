#include "jamvib/analyzer/io/output.hpp"

#include <limits.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "jamvib/analyzer/errors.hpp"

namespace jamvib {

void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string temporary = path + ".tmp." + std::to_string(getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw OutputError(path, "cannot write (directory missing or not writable?)");
    out << content;
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      throw OutputError(path, "write failed (disk full?)");
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw OutputError(path, "cannot rename the finished output into place");
  }
}

namespace {

// The file a path names, comparable whether or not it exists yet: the device and inode
// when it exists, else the canonical directory joined with the name.
struct FileIdentity {
  bool exists = false;
  dev_t device = 0;
  ino_t inode = 0;
  std::string path;
  bool operator==(const FileIdentity& other) const {
    return exists && other.exists ? device == other.device && inode == other.inode : path == other.path;
  }
};

FileIdentity identity_of(const std::string& path) {
  FileIdentity id;
  struct stat info{};
  if (stat(path.c_str(), &info) == 0) {
    id.exists = true;
    id.device = info.st_dev;
    id.inode = info.st_ino;
  }
  const auto slash = path.rfind('/');
  const std::string directory = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  char resolved[PATH_MAX];
  id.path = (realpath(directory.c_str(), resolved) ? std::string(resolved) : directory) + "/" + name;
  return id;
}

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "not a regular file";
}

}  // namespace

void check_output_paths(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs) {
  std::vector<FileIdentity> taken;
  for (const std::string& input : inputs) taken.push_back(identity_of(input));
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const std::string& output = outputs[k];
    if (output.empty()) continue;
    struct stat info{};
    if (lstat(output.c_str(), &info) == 0 && !S_ISREG(info.st_mode))
      throw UsageError("refusing to write " + output + ": it is " + kind_of(info.st_mode) +
                       " (outputs are written to a temporary file renamed over the target, which would replace it); "
                       "give a regular file's path");
    const FileIdentity id = identity_of(output);
    for (std::size_t i = 0; i < inputs.size(); ++i)
      if (id == taken[i]) throw UsageError("refusing to write " + output + ": it is the input " + inputs[i]);
    for (std::size_t j = 0; j < k; ++j)
      if (!outputs[j].empty() && id == identity_of(outputs[j]))
        throw UsageError("refusing to write " + output + " twice: two outputs of this command are that file (" +
                         outputs[j] + "); give another name");
  }
}

std::string with_extension(const std::string& path, const std::string& extension) {
  const auto slash = path.rfind('/');
  const auto dot = path.rfind('.');
  const bool has_extension = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return (has_extension ? path.substr(0, dot) : path) + extension;
}

}  // namespace jamvib
