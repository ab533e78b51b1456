// Checking where a command will write before it does any long work: a run that would fail at its last step
// (an output path that is a file, a directory that cannot be created or written) fails at once instead.
#pragma once

#include <string>

namespace t3tune {

// `dir` is an existing writable directory, or can be created: its nearest existing ancestor is a writable
// directory. Probes by creating (and removing) a temporary file, so it is right for root and read-only
// mounts too; creates nothing that stays. Throws InputError("OPTION: 'DIR' ...") naming the reason.
void CheckOutputDirectory(const std::string& dir, const std::string& option);

// `path` is not a directory, and its parent passes CheckOutputDirectory.
void CheckOutputFile(const std::string& path, const std::string& option);

}  // namespace t3tune
