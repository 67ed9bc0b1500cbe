#pragma once
// `ferry campaign SPEC --mpi` under mpirun or srun (built only when CMake finds MPI). Rank 0 owns the
// campaign folder: it hands out instance indices one at a time to whichever rank asks next, and
// writes every result; ranks 1 … P−1 run each instance they get in a worker process of their own
// (campaign/worker.h), exactly as `-j` does. Every rank reads the spec; the folder must be on a file
// system all ranks see (the scenario files and instance folders are read and written by the ranks).
#include "campaign/execute.h"

namespace ferry::campaign {

/// Initialises MPI, runs the campaign and finalises MPI. Returns true on rank 0, with `counts` set;
/// false on the other ranks. A single rank (mpirun -n 1) runs the instances itself, one at a time.
bool run_mpi(const Campaign& campaign, const ExecuteOptions& options, const InstanceRunner& runner, CampaignCounts& counts);

}  // namespace ferry::campaign
