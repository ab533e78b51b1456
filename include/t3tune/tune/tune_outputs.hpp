// What `t3tune tune` writes into its output directory (all atomically):
//   tuned.json    {"format": "t3tune-tuned/1", "gains": {name: value, ...} (the tuned variables only, so
//                 `t3tune simulate --config C --params tuned.json` applies them), "controller": the full tuned
//                 controller (every gain, composition, estimator model), "provenance": {tool, version, spec,
//                 config, algorithm, starts, seed, evaluations, initial_cost, best_cost}}. Nothing in it depends
//                 on the thread count or the machine, so runs that differ only in --threads give the same bytes.
//   history.csv   one row per evaluation (tune_history.hpp), streamed by the tuner while it runs when
//                 TuneOptions::history_path names DIR/history.csv, else written here from the summary.
//   summary.json  initial_cost, best_cost, improvement, algorithm, termination, evaluations, seed, starts,
//                 variables (initial and best) and the per-scenario breakdown before and after (cost, diverged,
//                 every term), plus the resolved spec. Like tuned.json and history.csv it is the same bytes for
//                 any threads x MPI ranks layout and for a resumed run.
//   session.json  what this session did where (not part of the result): processes, threads_per_process,
//                 replayed_evaluations, rollouts (simulated this session), wall_seconds (all sessions),
//                 session_seconds, bytes_sent / bytes_received by MPI rank 0, coordinator_wait_seconds (rank 0
//                 waiting for the other ranks).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "t3tune/core/csv_table.hpp"
#include "t3tune/tune/tuner.hpp"
#include "t3tune/tune/tuning_spec.hpp"

namespace t3tune {

constexpr const char* kTunedFormat = "t3tune-tuned/1";

nlohmann::json TunedParametersJson(const TuningSpec& spec, const TuneSummary& summary);
CsvTable TuneHistoryTable(const TuneSummary& summary);
nlohmann::json TuneSummaryJson(const TuningSpec& spec, const TuneSummary& summary);
nlohmann::json TuneSessionJson(const TuneSummary& summary);

// Writes DIR/tuned.json, DIR/history.csv, DIR/summary.json and DIR/session.json. Needs a non-empty history.
void WriteTuneOutputs(const std::string& dir, const TuningSpec& spec, const TuneSummary& summary);

}  // namespace t3tune
