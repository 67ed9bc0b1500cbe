#pragma once
// Every file Ferry reads goes through this one reader. A path given by a user may name a folder, a
// device that never ends (/dev/zero), a FIFO nobody writes to, or a file of gigabytes; each would
// cost unbounded time or memory. Only regular files up to a documented size are read
// (docs/robustness.md, "Limits"), and the error names the file and the option or field it came from.
#include <cstdint>
#include <filesystem>
#include <string>

namespace ferry {

inline constexpr std::uintmax_t kMiB = std::uintmax_t{1} << 20;

/// Size limits per kind of input. Each is far above what a real input of that kind needs (the
/// paper's scenarios are a few KB; its three bodies sampled at 100 Hz for an hour make a 180 MB
/// trajectory) and low enough that the text and the parser's copy of it stay well inside 2 GiB.
inline constexpr std::uintmax_t kMaxScenarioBytes = 1 * kMiB;     ///< scenario YAML (yaml-cpp: ~2 s per MiB)
inline constexpr std::uintmax_t kMaxTextInputBytes = 16 * kMiB;   ///< URDF, query, plan, HOA, DOT, sidecar
inline constexpr std::uintmax_t kMaxTrajectoryBytes = 256 * kMiB; ///< trajectory CSV
inline constexpr std::uintmax_t kMaxMeshFileBytes = 32 * kMiB;    ///< OBJ, STL, PLY, glTF, DAE (assimp: ~0.25 s per MiB)

/// What is wrong with reading `path` as an input of at most `max_bytes`: "file not found",
/// "is a folder, expected a file", "is not a regular file (a device, FIFO or socket)", "is larger
/// than N MiB (the limit for this input)"; empty when it can be read. For callers that locate the
/// problem themselves (a scenario field).
std::string input_file_problem(const std::filesystem::path& path, std::uintmax_t max_bytes);

/// Throws InputError "PATH: PROBLEM (WHAT)" when input_file_problem() finds one. `what` names where
/// the path came from: an option ("--plan"), a field, or the kind of file ("scenario").
void require_input_file(const std::filesystem::path& path, const std::string& what, std::uintmax_t max_bytes);

/// Reads a whole file after require_input_file(); never more than `max_bytes`, even when the file
/// grows while it is read.
std::string read_input_file(const std::filesystem::path& path, const std::string& what, std::uintmax_t max_bytes);

}  // namespace ferry
