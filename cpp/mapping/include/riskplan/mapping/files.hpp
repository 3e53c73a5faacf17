#pragma once
/// @file
/// Whole-file reads and atomic writes, shared by every file riskplan::mapping and
/// riskplan::motion write (maps, roadmap.json, PPDDL models, trajectories).

#include <string>

namespace riskplan::mapping {

/// Writes `contents` to `path` atomically: into a new temporary file next to it (same directory, so
/// that the rename stays on one file system), then renamed over `path`. Readers see the old file
/// or the whole new one, never a part; a failure (no such directory, `path` a directory, a full disk)
/// leaves the old file as it was and removes the temporary file. The new file gets the usual
/// permissions (0666 less the umask). Not a durability guarantee across power loss (no fsync).
/// Throws FileError (errors.hpp) naming `path` and the reason.
void write_file_atomically(const std::string& path, const std::string& contents);

/// The bytes of the file at `path`. Throws FileError naming `path` when it cannot be opened or read
/// (or is a directory).
std::string read_file(const std::string& path);

}  // namespace riskplan::mapping
