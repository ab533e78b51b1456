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

#include "t3tune/ident/identify.hpp"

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
  // The report JSON: the summary, the model's path and the options.
  nlohmann::json Report(const IdentifySummary& summary, const std::string& model_path) const;
};

}  // namespace t3tune
