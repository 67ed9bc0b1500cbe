# Module pipeline: plan -> simulate -> verify -> figures -> report as a library (pipeline/pipeline.h).
# It links no rendering: figures come through pipeline::FigureDrawer, implemented by the caller.
# One source per line.
ferry_add_module(pipeline
  SOURCES
    number_text.cc
    pipeline.cc
    report_markdown.cc
  PUBLIC_DEPS
    ferry::common
    ferry::scenario
    ferry::ltl
    ferry::planning_bridge
    ferry::verify
  PRIVATE_DEPS
    ferry::navfn
    nlohmann_json::nlohmann_json
)
