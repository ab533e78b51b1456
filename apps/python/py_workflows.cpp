// identify, simulate, tune and export: the command line's workflows, sharing its code (apps/t3tune/workflows/*_job)
// so that the same input gives the same numbers and the same bytes in the files written.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "py_bindings.hpp"
#include "py_convert.hpp"
#include "t3tune/core/csv_table.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/core/json_file.hpp"
#include "t3tune/core/output_location.hpp"
#include "t3tune/core/atomic_file.hpp"
#include "t3tune/ident/bootstrap_ensemble.hpp"
#include "t3tune/ident/ident_log.hpp"
#include "t3tune/io/model_file.hpp"
#include "t3tune/io/sim_config.hpp"
#include "t3tune/tune/rollout_problem.hpp"
#include "t3tune/tune/tune_outputs.hpp"
#include "workflows/export_job.hpp"
#include "workflows/identify_job.hpp"
#include "workflows/simulate_job.hpp"
#include "workflows/tune_job.hpp"

namespace t3tune::python {
namespace {

// Runs `work` on a worker thread while this thread, without the GIL, waits for it and checks for Ctrl-C every
// 50 ms. Ctrl-C sets *cancel, which the work polls (it then ends with Cancelled), and once the worker has
// ended KeyboardInterrupt is raised naming `what`; the caller writes nothing. Any other exception of the work,
// or of a Python signal handler, propagates as it is.
void RunInterruptibly(const std::string& what, std::atomic<bool>* cancel, const std::function<void()>& work) {
  std::mutex mutex;
  std::condition_variable ended;
  bool done = false;
  std::exception_ptr error;
  std::thread worker([&] {
    try {
      work();
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex);
    done = true;
    ended.notify_one();
  });
  std::optional<py::error_already_set> signal_error;
  for (bool finished = false; !finished;) {
    {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(mutex);
      ended.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; });
      finished = done;
    }
    if (!signal_error && PyErr_CheckSignals() != 0) {
      signal_error.emplace();  // takes the pending exception
      *cancel = true;
    }
  }
  {
    py::gil_scoped_release release;
    worker.join();
  }
  if (signal_error) {
    if (!signal_error->matches(PyExc_KeyboardInterrupt)) throw std::move(*signal_error);
    PyErr_SetString(PyExc_KeyboardInterrupt, (what + ": interrupted by Ctrl-C; nothing written").c_str());
    throw py::error_already_set();
  }
  if (error) std::rethrow_exception(error);
}

// A str with neither a newline nor a ':' is a path; other strs are YAML text (a one-line mapping has a ':').
bool IsYamlText(py::object value) {
  if (!py::isinstance<py::str>(value)) return false;
  const std::string s = value.cast<std::string>();
  return s.find('\n') != std::string::npos || s.find(':') != std::string::npos;
}

bool IsMapping(py::object value) {
  return py::isinstance<py::dict>(value) ||
         py::isinstance(value, py::module_::import("collections.abc").attr("Mapping"));
}

std::string WorkingDirectory() { return std::filesystem::current_path().string(); }

// A config or spec given as a dict, YAML text or a file: the text the library's parser reads. A dict becomes
// JSON text, which is YAML, so whatever the parser accepts (every key it will ever have) works unchanged.
struct YamlSource {
  std::string text, source, base_dir, path;  // path set when it is a file (then text is empty)
  bool from_dict = false;                     // text generated from a mapping: its lines are not the user's
};

YamlSource ReadYamlArgument(py::object value, const std::string& what) {
  YamlSource y;
  y.base_dir = WorkingDirectory();
  if (IsMapping(value)) {
    y.source = what;
    y.text = JsonFromPython(value, what).dump(2);
    y.from_dict = true;
  } else if (IsYamlText(value)) {
    y.source = what;
    y.text = value.cast<std::string>();
  } else {
    y.path = PathFromPython(value, what);
  }
  return y;
}

// The log of identify's data argument, converted to the chained form when choices.frame is "unicycle".
IdentLog IdentLogFromPython(py::object data, py::object columns, const IdentifyChoices& choices) {
  if (IsPathLike(data)) return choices.ReadLog(PathFromPython(data, "data"));
  if (IsMapping(data)) return choices.LogFromTable(TableFromColumns(data, "data"), "data");
  // A 2-D array with the column names.
  const py::array a = Float64Array(data, "data");
  if (a.ndim() != 2) {
    throw InputError("data: expected a path, a dict of columns or a 2-D array (rows, columns), got " +
                     std::to_string(a.ndim()) + " dimensions");
  }
  if (columns.is_none()) throw InputError("data: a 2-D array needs columns=[names], one per array column");
  const std::vector<std::string> names = columns.cast<std::vector<std::string>>();
  if (static_cast<py::ssize_t>(names.size()) != a.shape(1)) {
    throw InputError("data: " + std::to_string(names.size()) + " column names for an array of " +
                     std::to_string(a.shape(1)) + " columns");
  }
  py::dict d;
  for (size_t c = 0; c < names.size(); ++c) {
    d[py::str(names[c])] = a[py::make_tuple(py::slice(py::none(), py::none(), py::none()), py::int_(c))];
  }
  if (d.size() != names.size()) throw InputError("data: a column name is given twice");
  return choices.LogFromTable(TableFromColumns(d, "data"), "data");
}

py::tuple Identify(py::object data, py::object columns, const std::string& type, const std::vector<std::string>& inputs,
                   const std::vector<int>& mfs, const std::string& method, const std::string& frame,
                   const std::string& loss, double loss_scale, int threads, const std::string& derivatives, bool joint,
                   int max_iterations, int window, double smoothing, double interaction, double shape_prior,
                   double upper_width, double lower_width, double half_window, bool progress,
                   const std::string& chart, const std::vector<double>& wheels, double block,
                   bool auto_window, bool select, const std::vector<std::string>& select_types,
                   const std::vector<int>& select_mfs, const std::vector<double>& select_regularisations,
                   const std::vector<std::string>& select_methods, int folds, std::uint64_t seed, long max_fits,
                   py::object table, py::object bootstrap, std::uint64_t bootstrap_seed, py::object out,
                   py::object report) {
  IdentifyChoices c;
  c.type = type;
  c.inputs = inputs;
  c.mfs = mfs;
  c.method = method;
  c.frame = frame;
  c.loss = loss;
  c.derivatives = derivatives;
  c.chart = chart;
  c.wheels = wheels;
  IdentifyOptions& o = c.identify;
  o.loss_scale = loss_scale;
  o.num_threads = threads;
  o.variable_projection = !joint;
  o.max_iterations = max_iterations;
  o.window_samples = window;
  o.regularisation.smoothing = smoothing;
  o.regularisation.interaction = interaction;
  o.regularisation.shape = shape_prior;
  o.upper_width_factor = upper_width;
  o.lower_width_factor = lower_width;
  o.differentiator.half_window_steps = half_window;
  o.progress = progress;
  o.split.block_seconds = block;
  o.choose_half_window = auto_window;
  IdentifyOptions options = c.Resolve();  // checked before the log is read, as on the command line
  BootstrapOptions boot{-1};
  if (!bootstrap.is_none()) {
    boot.num_models = bootstrap.cast<int>();
    boot.seed = bootstrap_seed;
    boot.num_threads = options.num_threads;
    std::string why;
    if (!boot.IsValid(&why)) throw InputError("bootstrap: " + why);
    if (select) throw InputError("bootstrap and select: run the selection first, then bootstrap its choice");
  }
  const IdentLog log = IdentLogFromPython(data, columns, c);
  const std::string out_path = out.is_none() ? "" : PathFromPython(out, "out");
  const std::string report_path = report.is_none() ? (out_path.empty() ? "" : out_path + ".report.json")
                                                   : PathFromPython(report, "report");
  std::atomic<bool> cancel{false};
  options.cancel = &cancel;
  if (boot.num_models != -1) {
    // As --bootstrap: the models on resamples of the log's time blocks; out is the ensemble's index.
    BootstrapResult r;
    RunInterruptibly("identify", &cancel, [&] {
      const IdentData d = PrepareIdentData(log, options.inputs, options.differentiator, options.split, options.frame);
      r = BootstrapEnsemble(d, options, boot);
    });
    if (!out_path.empty()) WriteBootstrapEnsemble(out_path, r);
    py::list models;
    for (FlsModel& m : r.models) models.append(PyModel(std::move(m)));
    py::dict info;
    info["num_blocks"] = r.num_blocks;
    info["seed"] = r.seed;
    info["drawn_blocks"] = r.drawn_blocks;
    return py::make_tuple(models, info);
  }
  if (select) {
    // As --select: the cross-validated choice refitted on the whole log; with out, the model, the candidate
    // table (default OUT.candidates.csv) and the report are written as the command line writes them.
    SelectionChoices choices;
    choices.types = select_types;
    choices.methods = select_methods;
    choices.selection.mfs = select_mfs;
    choices.selection.regularisations = select_regularisations;
    choices.selection.folds = folds;
    choices.selection.seed = seed;
    choices.selection.max_fits = max_fits;
    const std::string table_path =
        table.is_none() ? (out_path.empty() ? "" : out_path + ".candidates.csv") : PathFromPython(table, "table");
    SelectJob job;
    RunInterruptibly("identify", &cancel, [&] { job = RunSelectJob(log, options, choices, out_path, table_path); });
    if (!out_path.empty()) WriteModelFile(out_path, job.result.model);
    if (!table_path.empty()) WriteFileAtomic(table_path, job.result.TableCsv());
    if (!report_path.empty()) WriteJsonFileAtomic(report_path, job.report);
    return py::make_tuple(PyModel(std::move(job.result.model)), PythonFromJson(job.report));
  }
  IdentifySummary summary;
  std::optional<FlsModel> model;
  RunInterruptibly("identify", &cancel, [&] { model = t3tune::Identify(log, options, &summary); });
  const nlohmann::json report_json = c.Report(summary, out_path);
  if (!out_path.empty()) WriteModelFile(out_path, *model);
  if (!report_path.empty()) WriteJsonFileAtomic(report_path, report_json);
  return py::make_tuple(PyModel(std::move(*model)), PythonFromJson(report_json));
}

py::dict Simulate(py::object config, py::object preset, py::object params, py::object out_dir) {
  ControllerPreset preset_value = ControllerPreset::kDefault;
  const bool has_preset = !preset.is_none();
  if (has_preset) {
    const std::string name = preset.cast<std::string>();
    if (!StringToControllerPreset(name, &preset_value)) {
      throw InputError("preset: '" + name + "' is not one of " + ControllerPresetNames());
    }
  }
  const ControllerPreset* override_preset = has_preset ? &preset_value : nullptr;
  SimConfig sim;
  if (config.is_none()) {
    sim = DefaultSimConfig(preset_value);
  } else {
    const YamlSource y = ReadYamlArgument(config, "config");
    sim = y.path.empty() ? ParseSimConfig(y.text, y.source, y.base_dir, override_preset, !y.from_dict)
                         : ReadSimConfig(y.path, override_preset);
  }
  if (!params.is_none()) {
    if (IsMapping(params)) {
      ApplySimulateParamsJson(JsonFromPython(params, "params"), "params", &sim);
    } else {
      ApplySimulateParams(PathFromPython(params, "params"), &sim);
    }
  }
  const std::string dir = out_dir.is_none() ? "" : PathFromPython(out_dir, "out_dir");
  Trajectory trajectory;
  SimulateJob job;
  std::atomic<bool> cancel{false};
  RunInterruptibly("simulate", &cancel, [&] { job = RunSimulateJob(sim, &trajectory, &cancel); });
  const CsvTable table = TrajectoryToCsv(trajectory);
  if (!dir.empty()) {
    WriteCsvAtomic(dir + "/trajectory.csv", table);
    WriteJsonFileAtomic(dir + "/summary.json", job.summary);
  }
  py::dict result;
  result["trajectory"] = ColumnsToDict(table);
  result["summary"] = PythonFromJson(job.summary);
  return result;
}

// Progress events from the tuner's threads to the calling (main) thread, which runs the Python callback and
// checks for Ctrl-C between waits.
struct ProgressQueue {
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<TuneProgress> events;
  bool done = false;
};

py::dict ProgressDict(const TuneProgress& p) {
  py::dict d;
  d["evaluations"] = p.evaluations;
  d["budget"] = p.budget;
  d["cost"] = p.cost;
  d["best_cost"] = p.best_cost;
  d["elapsed_seconds"] = p.elapsed_seconds;
  return d;
}

py::dict Tune(py::object spec_arg, py::object config, py::object out_dir, int threads, py::object seed,
              py::object max_evaluations, py::object max_time, py::object algorithm, py::object starts,
              py::object checkpoint_interval, bool resume, py::object progress) {
  const std::string config_override = config.is_none() ? "" : PathFromPython(config, "config");
  TuningSpec spec;
  std::string spec_name;
  if (spec_arg.is_none()) {
    spec_name = DefaultTuneSpecPath();
    spec = ReadTuningSpec(spec_name, config_override);
  } else {
    const YamlSource y = ReadYamlArgument(spec_arg, "spec");
    spec_name = y.path.empty() ? y.source : y.path;
    spec = y.path.empty() ? ParseTuningSpec(y.text, y.source, y.base_dir, config_override, !y.from_dict)
                          : ReadTuningSpec(y.path, config_override);
  }
  TuneOverrides ov;
  ov.threads = threads;
  if (!seed.is_none()) ov.seed = seed.cast<long long>();
  if (!max_evaluations.is_none()) ov.max_evaluations = max_evaluations.cast<int>();
  if (!max_time.is_none()) ov.max_time = max_time.cast<double>();
  if (!algorithm.is_none()) ov.algorithm = algorithm.cast<std::string>();
  if (!starts.is_none()) ov.starts = starts.cast<int>();
  if (!checkpoint_interval.is_none()) ov.checkpoint_interval = checkpoint_interval.cast<double>();
  ov.out_dir = out_dir.is_none() ? "" : PathFromPython(out_dir, "out_dir");
  ov.resume = resume;
  ov.show_progress = false;  // the callback is Python's progress; no line on stderr
  TuneOptions options = TuneOptionsFor(spec, ov, spec_name);
  if (!ov.out_dir.empty()) {  // the tuner streams history.csv and the checkpoint into it from the start
    CheckOutputDirectory(ov.out_dir, "out_dir");
    std::filesystem::create_directories(ov.out_dir);
  }
  if (!progress.is_none() && !PyCallable_Check(progress.ptr())) throw InputError("progress: expected a callable");

  ProgressQueue queue;
  std::atomic<bool> stop{false};
  options.stop_flag = &stop;
  options.on_progress = [&queue](const TuneProgress& p) {
    std::lock_guard<std::mutex> lock(queue.mutex);
    queue.events.push_back(p);
    queue.ready.notify_one();
  };
  RolloutProblem problem(spec);
  TuneSummary summary;
  std::exception_ptr error;
  std::thread worker([&] {
    try {
      t3tune::Tune(options, &problem, &summary);
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(queue.mutex);
    queue.done = true;
    queue.ready.notify_one();
  });

  // Until the tuner returns: wait without the GIL, then (with it) run the callback on each event and check
  // for Ctrl-C. KeyboardInterrupt - from the signal check or raised inside the callback - sets the stop flag
  // (the tuner then stops before its next candidate, keeping the best so far, as SIGINT does on the command
  // line); any other exception from the callback stops it too and is re-raised afterwards.
  bool interrupted = false;
  std::optional<py::error_already_set> callback_error;
  auto stop_for = [&](py::error_already_set&& e) {
    if (e.matches(PyExc_KeyboardInterrupt)) {
      interrupted = true;
    } else {
      callback_error.emplace(std::move(e));
    }
    stop = true;
  };
  auto join = [&] {
    py::gil_scoped_release release;
    worker.join();
  };
  try {
    for (bool finished = false; !finished;) {
      std::deque<TuneProgress> events;
      {
        py::gil_scoped_release release;
        std::unique_lock<std::mutex> lock(queue.mutex);
        queue.ready.wait_for(lock, std::chrono::milliseconds(50),
                             [&] { return queue.done || !queue.events.empty(); });
        events.swap(queue.events);
        finished = queue.done;
      }
      for (const TuneProgress& p : events) {
        if (progress.is_none() || interrupted || callback_error) break;
        try {
          progress(ProgressDict(p));
        } catch (py::error_already_set& e) {
          stop_for(std::move(e));
        }
      }
      if (!interrupted && !callback_error && PyErr_CheckSignals() != 0) stop_for(py::error_already_set());
    }
  } catch (...) {  // never leave with the worker running (std::thread would terminate the process)
    stop = true;
    join();
    throw;
  }
  join();
  if (error) std::rethrow_exception(error);
  if (callback_error) throw std::move(*callback_error);
  if (summary.history.empty()) {
    // As the command line: nothing to keep or write.
    PyErr_SetString(PyExc_KeyboardInterrupt,
                    "tune: interrupted before the first evaluation finished; nothing written");
    throw py::error_already_set();
  }
  if (!ov.out_dir.empty()) WriteTuneOutputs(ov.out_dir, spec, summary);

  const nlohmann::json tuned = TunedParametersJson(spec, summary);
  py::dict result;
  result["termination"] = TuneTerminationToString(summary.termination);
  result["interrupted"] = summary.termination == TuneTermination::kInterrupted;
  result["message"] = summary.message;
  result["initial_cost"] = summary.initial_cost();
  result["best_cost"] = summary.best_cost();
  result["evaluations"] = summary.evaluations;
  result["gains"] = PythonFromJson(tuned.at("gains"));
  result["history"] = ColumnsToDict(TuneHistoryTable(summary));
  result["tuned"] = PythonFromJson(tuned);
  result["summary"] = PythonFromJson(TuneSummaryJson(spec, summary));
  result["report"] = summary.FullReport();
  return result;
}

std::vector<std::string> Export(py::object params, py::object preset, py::object out_dir, const std::string& name,
                                const std::string& precision, bool header_only) {
  ExportRequest q;
  if (!params.is_none()) q.params_path = PathFromPython(params, "params");
  if (!preset.is_none()) q.preset = preset.cast<std::string>();
  q.out_dir = PathFromPython(out_dir, "out_dir");
  q.name = name;
  q.precision = precision;
  q.header_only = header_only;
  return RunExportJob(q).written;
}

}  // namespace

void BindWorkflows(py::module_& m) {
  const IdentifyOptions d;  // the defaults, shared with the command line
  const SelectionOptions ds;
  m.def("identify", &Identify, py::arg("data"), py::arg("columns") = py::none(), py::kw_only(),
        py::arg("type") = "t1", py::arg("inputs") = std::vector<std::string>{"z1", "z2", "z3"},
        py::arg("mfs") = std::vector<int>{3}, py::arg("method") = "equation", py::arg("frame") = "plant",
        py::arg("loss") = "none", py::arg("loss_scale") = d.loss_scale, py::arg("threads") = d.num_threads,
        py::arg("derivatives") = "analytic", py::arg("joint") = false, py::arg("max_iterations") = d.max_iterations,
        py::arg("window") = d.window_samples, py::arg("smoothing") = d.regularisation.smoothing,
        py::arg("interaction") = d.regularisation.interaction, py::arg("shape_prior") = d.regularisation.shape,
        py::arg("upper_width") = d.upper_width_factor, py::arg("lower_width") = d.lower_width_factor,
        py::arg("half_window") = d.differentiator.half_window_steps, py::arg("progress") = false,
        py::arg("chart") = "x", py::arg("wheels") = std::vector<double>{}, py::arg("block") = d.split.block_seconds, py::arg("auto_window") = false, py::arg("select") = false,
        py::arg("select_types") = std::vector<std::string>{"t1", "t2", "t3"}, py::arg("select_mfs") = ds.mfs,
        py::arg("select_regularisations") = ds.regularisations,
        py::arg("select_methods") = std::vector<std::string>{"equation"}, py::arg("folds") = ds.folds,
        py::arg("seed") = ds.seed, py::arg("max_fits") = ds.max_fits, py::arg("table") = py::none(),
        py::arg("bootstrap") = py::none(), py::arg("bootstrap_seed") = BootstrapOptions().seed,
        py::arg("out") = py::none(), py::arg("report") = py::none(),
        R"doc(Fits a T1/T2/T3 FLS model of F + d (frame='error': F(z) - F(zd) + d) to a log, as `t3tune identify`.

data: a CSV path (the command line's --data), a dict {column: 1-D float64 array} or a 2-D float64 array with
  columns=[names]. The log needs t, z1, z2, z3, u1, u2 (F_true optional, for the report); rows are numbered
  from 1 in messages ("data:17: column 't': ...").
The keyword options are the command line's (--type, --inputs, --mfs, --method, --frame, --loss, --loss-scale,
  --threads, --derivatives, --joint, --max-iterations, --window, --smoothing, --interaction, --shape-prior,
  --upper-width, --lower-width, --half-window, --progress, --chart, --wheels, --block, --auto-window) with the
  same defaults; frame='unicycle' converts a robot-coordinates log (a path, columns or an array) first.
select=True: as --select, the type, MFs, regularisation and method chosen by cross-validation over
  select_types, select_mfs, select_regularisations, select_methods (--select-*), folds, seed, max_fits, then
  refitted on the whole log; table: the candidate CSV (default OUT.candidates.csv when out is given).
bootstrap=N: as --bootstrap N (bootstrap_seed: --bootstrap-seed), N models on resamples of the log's time
  blocks; out is then the ensemble's index. Returns ([Model] * N, {"num_blocks", "seed", "drawn_blocks"}).
out / report: when given, the model file and the report JSON are written as the command line writes them
  (report defaults to OUT.report.json).
Returns (model, report): a Model and the report dict (RMSEs, Ceres summary, times, options; with select, the
  candidates and the choice).
Runs without the GIL. Raises InputError for bad options or data; Ctrl-C stops it within one Ceres iteration
and raises KeyboardInterrupt, writing nothing.)doc");

  m.def("simulate", &Simulate, py::arg("config") = py::none(), py::kw_only(), py::arg("preset") = py::none(),
        py::arg("params") = py::none(), py::arg("out_dir") = py::none(),
        R"doc(One closed-loop simulation of the controller on the chained-form robot, as `t3tune simulate`.

config: None (the case study), a dict with the config file's layout ({"scenario": {...}, "controller": {...}}),
  YAML text (a str with a newline or a ':'), or a path to a YAML config file. A dict or text is read by the same
  parser as a file (relative paths in it resolve against the working directory).
preset: 'default' or 'paper', overriding the config's controller.preset (--preset).
params: a parameter file / tuned.json path, or a dict {"gains": {name: value}} applied on top (--params).
out_dir: when given, writes out_dir/trajectory.csv and out_dir/summary.json as the command line does.
Returns {"trajectory": {column: 1-D float64 array} (t, z1..z3, zd1..zd3, e1..e3, u1, u2, ..., Fhat, F_true,
  saturated), "summary": dict (tracking_rmse, energy, status, diverged, ..., scenario, controller)}.
A diverging run is a status in the summary, not an exception. Runs without the GIL; Ctrl-C stops it within
one control period and raises KeyboardInterrupt, writing nothing.)doc");

  m.def("tune", &Tune, py::arg("spec") = py::none(), py::kw_only(), py::arg("config") = py::none(),
        py::arg("out_dir") = py::none(), py::arg("threads") = 0, py::arg("seed") = py::none(),
        py::arg("max_evaluations") = py::none(), py::arg("max_time") = py::none(), py::arg("algorithm") = py::none(),
        py::arg("starts") = py::none(), py::arg("checkpoint_interval") = py::none(), py::arg("resume") = false,
        py::arg("progress") = py::none(),
        R"doc(Tunes the controller's gains over the spec's scenario ensemble (NLopt), as `t3tune tune`.

spec: None (tuning/paper.yaml), a dict with the spec file's layout, YAML text, or a path to a spec file.
config: a base simulation config path, overriding the spec's config: (--config).
out_dir: when given, writes tuned.json, history.csv, summary.json and the checkpoint there, as the command line
  does; resume=True continues from out_dir/checkpoint.jsonl.
threads (0 = every core), seed, max_evaluations, max_time (s), algorithm, starts, checkpoint_interval (s):
  the command line's overrides. The result does not depend on threads.
progress: called as progress(info) on the calling thread after each evaluation, info = {"evaluations",
  "budget", "cost", "best_cost", "elapsed_seconds"}.
Ctrl-C (KeyboardInterrupt, also raised inside progress) stops the tuning cleanly before the next candidate and
returns the best so far with termination 'interrupted' (KeyboardInterrupt is raised only when not even the
initial evaluation finished). Any other exception from progress stops it and is re-raised.
Returns {"termination", "interrupted", "message", "initial_cost", "best_cost", "evaluations", "gains" (the
  tuned variables), "history" ({column: array}, history.csv's columns), "tuned" (tuned.json), "summary"
  (summary.json), "report" (the command line's text)}. Runs without the GIL.)doc");

  m.def("export", &Export, py::arg("params") = py::none(), py::kw_only(), py::arg("preset") = py::none(),
        py::arg("out_dir"), py::arg("name") = "t3tune_controller", py::arg("precision") = "double",
        py::arg("header_only") = false,
        R"doc(Writes the parameter file and dependency-free C99 of a controller, as `t3tune export`.

params: a parameter file (t3tune-params/1) or tune's tuned.json path; or preset='default' / 'paper' (exactly one).
out_dir: the directory; name: the C identifier prefixing symbols and files; precision: 'double' or 'float';
header_only: one NAME.h (define NAME_IMPLEMENTATION in one translation unit).
Returns the paths written: out_dir/NAME_params.json, then NAME.h and NAME.c (or NAME.h alone).)doc");
}

}  // namespace t3tune::python
