#pragma once
// The campaign's InstanceRunner: the whole loop of `ferry run` (pipeline::run_scenario_file) into the
// instance's folder, its record taken from the run's Report.
#include "campaign/instance_runner.h"

namespace ferry::app {

class RunPipelineInstanceRunner : public campaign::InstanceRunner {
 public:
  campaign::InstanceResult run(const campaign::InstanceTask& task) const override;
};

}  // namespace ferry::app
