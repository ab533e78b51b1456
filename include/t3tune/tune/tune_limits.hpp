// Bounds of the tuner's inputs that every reader of them shares (the spec, the checkpoint, the command line),
// so that no file makes a reader allocate beyond what a run can use.
#pragma once

namespace t3tune {

// The most starts a run may have (a spec's `starts`, `tune --starts`, a checkpoint's num_starts and start
// indices).
constexpr int kMaxTuneStarts = 10000;

}  // namespace t3tune
