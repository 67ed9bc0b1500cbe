#pragma once
// The campaign's InstanceRunner for this build: the whole loop of `ferry run` (apps/run_pipeline.h)
// into the instance's folder, then the record's fields read back from the files that run wrote.
// It is the one place to change when the loop is available as a library returning its report.
#include "campaign/instance_runner.h"

namespace ferry::app {

class RunPipelineInstanceRunner : public campaign::InstanceRunner {
 public:
  campaign::InstanceResult run(const campaign::InstanceTask& task) const override;
};

}  // namespace ferry::app
