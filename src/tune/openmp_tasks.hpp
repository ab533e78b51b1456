// T3TUNE_OMP(directive): an OpenMP pragma when the library is built with OpenMP, nothing otherwise (the same
// code then runs its tasks in place, in order). Private to src/tune.
#pragma once

#ifdef T3TUNE_WITH_OPENMP
#include <omp.h>
#define T3TUNE_OMP(directive) _Pragma(#directive)
#else
#define T3TUNE_OMP(directive)
#endif
