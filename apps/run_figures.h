#pragma once
// The figures of `ferry run` and `ferry demo` (pipeline::FigureDrawer over viz/): Fig. 2 per motion
// round, Fig. 3 of the transition system, Fig. 4 snapshots, the time series and the video. In a build
// without rendering the drawer only notes that figures were skipped.
#include <memory>

#include "pipeline/pipeline.h"

namespace ferry::app {

/// The drawer for a run; `video` adds the animation of the whole run.
std::unique_ptr<pipeline::FigureDrawer> run_figure_drawer(bool video);

}  // namespace ferry::app
