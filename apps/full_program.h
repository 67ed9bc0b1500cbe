#pragma once
// `ferry` is two executables built from the same commands (docs/architecture.md "Two programs"). The
// front program `ferry` links neither rendering (EGL, OpenGL, OpenCV, Graphviz, FFmpeg) nor physics
// (Bullet, the controller), so that `ferry ltl`, `check`, `plan`, `query`, `verify` and
// `--help` start in milliseconds instead of loading 244 shared libraries. The commands listed here
// live in `ferry-full`, which has every command; the front program lists them in its help and, when
// one is asked for, replaces itself with `ferry-full` (same folder, same arguments).
#include <string_view>

namespace ferry::app {

struct FullProgramCommand {
  const char* name;
  const char* description;
  int order;  ///< position in `ferry --help`
};

inline constexpr FullProgramCommand kFullProgramCommands[] = {
    {"simulate", "Run a scenario's rounds in the physics plant under the navigation-function controller", 40},
#ifdef FERRY_WITH_RENDERING
    {"render", "Draw the paper's figures (Figs. 2-4), time series and videos, headless", 80},
#endif
    {"run", "The whole loop: plan from the LTL tasks, simulate every round, verify it, write figures and a report", 80},
    {"demo", "Run both of the paper's Sec. 5 experiments (Fig. 2 and Figs. 3-4) into out/ and summarize", 90},
    {"campaign", "Many verified runs of one experiment (seeds, sweeps, generated scenarios) with statistics", 95},
};

/// The entry of kFullProgramCommands named `name` (a name not in the table is a bug: std::logic_error).
const FullProgramCommand& full_program_command(std::string_view name);

}  // namespace ferry::app
