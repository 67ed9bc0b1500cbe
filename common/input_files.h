#pragma once
// The files a command has read, so that no output of the same command can land on one of them
// (`ferry plan s.yaml -o s.yaml` must not replace the scenario) and no output folder can swallow one.
// Every reader records its file through common/read_file.h. The record is per process, which fits
// one command per process; a process that runs many commands (a campaign in-process) would need it
// scoped per command.
#include <filesystem>
#include <vector>

namespace ferry {

/// Records `path` as an input of this process (its canonical form; a missing file is not recorded).
void note_input_file(const std::filesystem::path& path);

/// The inputs recorded so far, canonical, in the order first read.
std::vector<std::filesystem::path> input_files();

/// True when `inner` is `outer` or lies below it (both absolute and normal, e.g. canonical): an output
/// folder `outer` would swallow `inner`.
bool path_is_within(const std::filesystem::path& inner, const std::filesystem::path& outer);

/// Throws InputError if `output` names an existing file that this process read as an input.
void require_not_an_input(const std::filesystem::path& output);

}  // namespace ferry
