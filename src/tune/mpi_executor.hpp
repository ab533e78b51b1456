// The MPI scenario executor (see t3tune/tune/scenario_executor.hpp); only in builds with T3TUNE_WITH_MPI.
#pragma once

#include <memory>

#include "t3tune/tune/scenario_executor.hpp"

namespace t3tune {

#ifdef T3TUNE_WITH_MPI
// Initialises MPI (MPI_THREAD_SERIALIZED: only one thread of rank 0 talks to MPI at a time); finalises it when
// destroyed, after rank 0 has told the serving ranks to stop.
std::unique_ptr<ScenarioExecutor> MakeMpiExecutor(int threads_per_rank);
#endif

}  // namespace t3tune
