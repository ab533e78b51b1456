// What `t3tune identify` and the Python module's identify() share: the options as the front ends spell them
// (names for the type, method, frame, loss and derivatives), resolved and checked, and the report written
// beside the model.
//
//   IdentifyChoices c;  c.type = "t2";  c.inputs = {"z1", "z2", "z3", "t"};  c.mfs = {2, 5, 2, 8};
//   IdentifyOptions o = c.Resolve();                       // InputError("--type: expected t1, t2 or t3, ...")
//   FlsModel m = Identify(log, o, &summary);
//   nlohmann::json report = c.Report(summary, "model.json");
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "t3tune/core/csv_table.hpp"
#include "t3tune/ident/identify.hpp"
#include "t3tune/ident/model_selection.hpp"

namespace t3tune {

struct IdentifyChoices {
  IdentifyOptions identify;  // everything but the fields below, which Resolve() fills in
  std::string type = "t1", method = "equation", frame = "plant", loss = "none", derivatives = "analytic";
  std::string consequents = "constant", output_reading = "own-level";
  std::vector<std::string> inputs = {"z1", "z2", "z3"};
  std::vector<int> mfs = {3};
  // frame "unicycle": the log is in robot coordinates (t, x, y, theta, v, omega, or wheel speeds wl, wr with
  // wheels = {radius, track} [m]), converted through the chart ("x" or "heading") and fitted in the plant frame.
  std::string chart = "x";
  std::vector<double> wheels;

  IdentifyOptions Resolve() const;
  // The log at `path`, converted to the chained form when the frame is "unicycle".
  IdentLog ReadLog(const std::string& path) const;
  // The same for a table already read (the Python module's columns); `source` names it in messages.
  IdentLog LogFromTable(const CsvTable& table, const std::string& source) const;
  // The report JSON: the summary, the model's path and the options.
  nlohmann::json Report(const IdentifySummary& summary, const std::string& model_path) const;
};

// `identify --select`: the candidate grid as the front ends spell it (types and methods by name).
struct SelectionChoices {
  SelectionOptions selection;  // mfs, regularisations, folds, seed, max_fits; base, types, methods are filled in
  std::vector<std::string> types = {"t1", "t2", "t3"}, methods = {"equation"};
  std::vector<std::string> consequents;  // empty: the identify options' consequent order alone
};

struct SelectJob {
  SelectionResult result;
  nlohmann::json report;    // the report JSON (ToJson, with "model" and "table")
  double half_window = 0.0;  // the differentiator half-window used (chosen by GCV when choose_half_window)
  long fits_recorded = 0;    // (group, fold) fits taken from the progress file instead of being run
};

// The progress file of a selection (format kSelectionProgressFormat): tune_checkpoint.hpp's chained lines,
// header {"format", "identity"}, then one line per finished (group, fold) fit, appended (and synced) as each
// ends: {"group": {type, mfs, regularisation, method, consequents}, "fold": f, "held_out_rmse": [per stage],
// "seconds": [per stage]} (non-finite numbers as the strings "inf", "-inf", "nan").
constexpr const char* kSelectionProgressFormat = "t3tune-selection-progress/1";

struct SelectProgressOptions {
  std::string path;          // where the fits are appended while the selection runs (empty: nowhere)
  bool resume = false;       // take the fits recorded in `path` (when it exists) instead of fitting them again
  std::string finished_path; // with resume and no `path`: a finished run's progress, copied to `path` first
  nlohmann::json identity;   // what binds the file to the run (the log's checksum, the options)
};

// Cross-validated selection over `identify`'s inputs, differentiator, split, iterations, threads and cancel
// flag, then the refit of the choice on the whole log. Names, grid and folds are checked (InputError
// "--select-types: ...", "identify --select: ...") before any fit, and so is a progress file to resume from
// (another identity, an edited or damaged line: InputError "PATH:LINE: ..."); nothing but the progress file
// is written. With `progress.resume` the fits recorded there are not run again, and the result is the same
// bytes as an uninterrupted selection's (the seconds aside).
SelectJob RunSelectJob(const IdentLog& log, const IdentifyOptions& identify, const SelectionChoices& choices,
                       const std::string& model_path, const std::string& table_path,
                       const SelectProgressOptions& progress = {});

}  // namespace t3tune
