#pragma once
// Ferry never overwrites a file it did not write (README). A single-file output (`plan -o`,
// `render -o`, …) may land where an earlier run of Ferry wrote the same output, and that file is
// replaced; anything else there is the user's and is refused. Ferry tells its own files by what they
// hold (docs/formats.md, "Single-file outputs"): no ledger beside them, so a file copied or renamed
// keeps being recognised, and a file a user wrote under that name is never mistaken for Ferry's.
#include <filesystem>
#include <string>

namespace ferry {

/// The text every Ferry output that has no `format` field carries near its start or its end: the
/// first line of a DOT, YAML or SVG file, a PNG `tEXt` chunk, a JPEG comment, a PDF's last comment,
/// a video's `comment` tag.
inline constexpr char kWrittenByFerry[] = "Written by Ferry";

/// Whether the regular file at `path` is one of Ferry's outputs:
/// - JSON: an object whose top-level `format` starts with "ferry-" (plan, trajectory sidecar, verify
///   report), or `ferry query`'s answers (an array of objects holding exactly `id` and `value`);
/// - CSV: a trajectory, whose header starts with "t,round,";
/// - anything else: kWrittenByFerry within its first or its last MiB.
/// An empty file holds nothing to lose and counts as replaceable (a name made by `mktemp`).
bool replaceable_by_ferry(const std::filesystem::path& path);

/// Throws InputError naming `path` when it exists and Ferry may not replace it: a folder, a symbolic
/// link, a device, or a file replaceable_by_ferry() does not recognise.
void require_replaceable(const std::filesystem::path& path);

}  // namespace ferry
