// The Python module's C++ half, `shankcal._shankcal`: numpy arrays into the library's
// types and out again, and the library's errors as Python exceptions. It drives the
// library the way the CLI does (src/cli/command_*.cc), with the same functions and in the
// same order, so that a numpy call gives the CLI's numbers; python/shankcal/__init__.py
// wraps it in the public API (DataFrames, keyword checks, docstrings).
//
// Copies: an input array is read in place when it is float64 and C-contiguous (numpy's
// default), and copied once into the library's Recording (which owns its samples);
// calibrate() checks an accelerometer array and reads gravity from it in blocks of 65536
// samples (each copied in turn), never the whole. Arrays returned are
// views of the library's own vectors, handed over without a copy.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "estimators/axis_detection.h"
#include "io/json_fields.h"
#include "io/options_json.h"
#include "shankcal/angles.h"
#include "shankcal/apply.h"
#include "shankcal/calibration.h"
#include "shankcal/calibration_file.h"
#include "shankcal/csv_reader.h"
#include "shankcal/errors.h"
#include "shankcal/grid_search.h"
#include "shankcal/output_files.h"
#include "shankcal/recording_arrays.h"
#include "shankcal/result_io.h"
#include "shankcal/simulator.h"
#include "shankcal/windows.h"

namespace py = pybind11;

namespace shankcal::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// float64, C order: taken as it is when it already is, converted (copied) when not.
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double),
              "an n x 3 array views std::vector<Eigen::Vector3d> without a copy");

// A vector's storage as a numpy array that owns it: moved, never copied.
template <typename T>
py::array Hand(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  const double* data = owned->empty() ? nullptr : reinterpret_cast<const double*>(owned->data());
  if (data == nullptr) return py::array_t<double>(shape);
  std::vector<py::ssize_t> strides(shape.size(), sizeof(double));
  if (shape.size() == 2) strides[0] = static_cast<py::ssize_t>(3 * sizeof(double));
  return py::array_t<double>(shape, strides, data, free_when_done);
}
py::array HandColumn(std::vector<double>&& t_s) {
  const auto n = static_cast<py::ssize_t>(t_s.size());
  return Hand(std::move(t_s), {n});
}
py::array HandVectors(std::vector<Eigen::Vector3d>&& v) {
  const auto n = static_cast<py::ssize_t>(v.size());
  return Hand(std::move(v), {n, 3});
}

// One float64 column per (name, field) over `rows`, as a dict of arrays (a DataFrame's
// columns in __init__.py).
template <typename Row>
py::dict Columns(const std::vector<Row>& rows,
                 std::initializer_list<std::pair<const char*, std::function<double(const Row&)>>>
                     fields) {
  py::dict columns;
  for (const auto& [name, field] : fields) {
    std::vector<double> column;
    column.reserve(rows.size());
    for (const Row& row : rows) column.push_back(field(row));
    columns[name] = HandColumn(std::move(column));
  }
  return columns;
}

// t_s (n,), gyro (n, 3) and accel (n, 3) or None, with their shapes checked (InputError
// naming `name`, as any other bad input); the arrays must outlive the result.
SampleArrays Samples(const std::string& name, const DoubleArray& t_s, const DoubleArray& gyro,
                     const std::optional<DoubleArray>& accel, const char* gyro_name) {
  auto shape = [](const DoubleArray& a) {
    std::string text = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) {
      text += (d ? ", " : "") + std::to_string(a.shape(d));
    }
    return text + (a.ndim() == 1 ? ",)" : ")");
  };
  if (t_s.ndim() != 1) {
    throw InputError(name, 0, "", "t_s has shape " + shape(t_s) + "; it must be (n,)");
  }
  const py::ssize_t n = t_s.shape(0);
  auto require_n_by_3 = [&](const DoubleArray& a, const std::string& array) {
    if (a.ndim() != 2 || a.shape(0) != n || a.shape(1) != 3) {
      throw InputError(name, 0, "",
                       array + " has shape " + shape(a) + "; it must be (n, 3) with n = " +
                           std::to_string(n) + ", the length of t_s");
    }
  };
  require_n_by_3(gyro, gyro_name);
  if (accel) require_n_by_3(*accel, "accel_m_s2");
  SampleArrays samples;
  samples.count = static_cast<std::size_t>(n);
  samples.t_s = t_s.data();
  samples.gyro = gyro.data();
  samples.accel_m_s2 = accel ? accel->data() : nullptr;
  return samples;
}

// Arrays in `gyro_unit` and the caller's `axes`, read as a file with the defaults would be.
CsvReadOptions ReadOptions(const std::string& gyro_unit, const std::string& axes, int threads) {
  CsvReadWords words;
  words.gyro_unit = gyro_unit;
  words.axes = axes;
  return ParseCsvReadOptions(words, threads);
}

// A recording from arrays in `gyro_unit` and the caller's `axes` (the CSV reader's options,
// so that a DataFrame in deg/s and another axis order is read as a file would be).
Recording RecordingFrom(const std::string& name, const DoubleArray& t_s, const DoubleArray& gyro,
                        const std::optional<DoubleArray>& accel, const CsvReadOptions& options) {
  const char* gyro_name =
      options.gyro_unit == GyroUnit::kDegPerSecond ? "gyro_deg_s" : "gyro_rad_s";
  return RecordingFromArrays(name, Samples(name, t_s, gyro, accel, gyro_name), options);
}

py::tuple RecordingTuple(Recording&& recording) {
  py::object accel = py::none();
  if (recording.has_accel()) accel = HandVectors(std::move(recording.accel_m_s2));
  return py::make_tuple(HandColumn(std::move(recording.t_s)),
                        HandVectors(std::move(recording.gyro_rad_s)), accel, recording.source);
}

py::tuple ReadCsv(const std::string& path, const std::string& gyro_unit, const std::string& axes,
                  int threads, bool keep_accel, const std::string& time_unit,
                  const std::string& columns, double rate_hz, bool header,
                  const std::string& nonfinite) {
  // As the CLI's reading flags say it (their messages name those flags).
  CsvReadOptions options = ParseCsvReadOptions(
      {gyro_unit, axes, time_unit, columns, rate_hz, header, nonfinite}, threads);
  options.keep_accel = keep_accel;
  Recording recording;
  {
    py::gil_scoped_release release;
    recording = ReadRecordingCsv(path, options);
  }
  return RecordingTuple(std::move(recording));
}

py::dict Grid(const std::string& name, const DoubleArray& t_s, const DoubleArray& gyro,
              const std::string& gyro_unit, const std::string& axes, double window_s,
              int step_deg, int threads) {
  WindowOptions window_options;
  window_options.length_s = window_s;
  GridOptions grid_options;  // checked by GridRecording, before any work
  grid_options.step_deg = step_deg;
  grid_options.threads = threads;
  CsvReadOptions read = ReadOptions(gyro_unit, axes, threads);
  read.float32_gyro = true;  // the rates as the CLI's grid holds them
  std::vector<GridWindowResult> grid;
  {
    py::gil_scoped_release release;
    const Recording recording = RecordingFrom(name, t_s, gyro, std::nullopt, read);
    grid = GridRecording(name, recording, window_options, grid_options).grid;
  }
  using W = GridWindowResult;
  return Columns<W>(grid, {{"t", [](const W& w) { return w.t_center_s; }},
                           {"grid_deg", [](const W& w) { return w.grid_deg; }},
                           {"stl_min_rad", [](const W& w) { return w.stl_min_rad; }},
                           {"stl_mean_rad", [](const W& w) { return w.stl_mean_rad; }}});
}

// A keyword's value as the JSON value the options reader checks (a number for a float
// field, an integer for an int field, ...); anything else is passed as a string, which
// the reader refuses naming the keyword and what it wanted.
nlohmann::json KeywordValue(const py::handle& value) {
  static const py::object numpy_bool = py::module_::import("numpy").attr("bool_");
  static const py::object numpy_integer = py::module_::import("numpy").attr("integer");
  static const py::object numpy_floating = py::module_::import("numpy").attr("floating");
  if (py::isinstance<py::bool_>(value) || py::isinstance(value, numpy_bool)) {
    return value.cast<bool>();
  }
  if (py::isinstance<py::int_>(value) || py::isinstance(value, numpy_integer)) {
    // Too large for 64 bits: a double, which the reader's integer fields refuse.
    try {
      return value.cast<long long>();
    } catch (const py::cast_error&) {
      return value.cast<double>();
    }
  }
  if (py::isinstance<py::float_>(value) || py::isinstance(value, numpy_floating)) {
    return value.cast<double>();
  }
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  return nlohmann::json::array();  // "must be a number, not array", naming the keyword
}

CalibrationOptions OptionsFrom(const py::dict& keywords) {
  nlohmann::json object = nlohmann::json::object();
  for (const auto& [key, value] : keywords) object[key.cast<std::string>()] = KeywordValue(value);
  return OptionsFromKeywords(object);
}

// A calibration: computed here (with its per-window estimates, options and run, which its
// JSON records), or read back from its file (the model only, and the file's text).
class PyCalibration {
 public:
  PyCalibration(CalibrationResult result, CalibrationOptions options, RunInfo run)
      : result_(std::make_shared<const CalibrationResult>(std::move(result))),
        options_(std::move(options)),
        run_(std::move(run)) {
    static_cast<Calibration&>(model_) = *result_;
    model_.path = run_.input_path;
    model_.read = run_.read;
    model_.recording = run_.recording;
    model_.leg_frame_recorded = true;
  }
  PyCalibration(CalibrationFile file, std::string text)
      : model_(std::move(file)), text_(std::move(text)) {}

  static PyCalibration Load(const std::string& path) {
    std::string text = ReadJsonFileText(path, "calibration file");
    CalibrationFile file = ParseCalibrationJson(text, path);  // before text is moved
    return PyCalibration(std::move(file), std::move(text));
  }

  bool from_file() const { return result_ == nullptr; }
  const CalibrationFile& model() const { return model_; }

  template <typename Evaluate>
  py::array AtTimes(const DoubleArray& t_s, Evaluate evaluate) const {
    std::vector<double> out(static_cast<std::size_t>(t_s.size()));
    const double* t = t_s.data();
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = evaluate(t[k]);
    py::array array = HandColumn(std::move(out));
    return array.reshape(std::vector<py::ssize_t>(t_s.shape(), t_s.shape() + t_s.ndim()));
  }
  py::array OffsetDeg(const DoubleArray& t_s) const {
    return AtTimes(t_s, [this](double t) { return model_.OffsetDeg(t); });
  }
  // A file holds each knot's sigma but not their covariance, which a time's sigma needs.
  py::array SigmaDeg(const DoubleArray& t_s) const {
    if (from_file()) return AtTimes(t_s, [](double) { return kNaN; });
    return AtTimes(t_s, [this](double t) { return model_.OffsetSigmaDeg(t); });
  }
  py::array BiasRadS(const DoubleArray& t_s) const {
    std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(t_s.size()));
    const double* t = t_s.data();
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = model_.BiasRadS(t[k]);
    return HandVectors(std::move(out));
  }

  py::dict Steps() const {
    using S = ReseatStep;
    return Columns<S>(model_.steps, {{"t_s", [](const S& s) { return s.t_s; }},
                                     {"size_deg", [](const S& s) { return s.size_deg; }},
                                     {"sigma_deg", [](const S& s) { return s.sigma_deg; }},
                                     {"pause_begin_s", [](const S& s) { return s.pause_begin_s; }},
                                     {"pause_end_s", [](const S& s) { return s.pause_end_s; }}});
  }

  // OFF.csv's columns (WriteOffsetCsv), at full precision; grid_deg NaN where a window has
  // no grid minimiser. None for a calibration read from its file, which holds no windows.
  py::object Windows() const {
    if (from_file()) return py::none();
    using W = WindowEstimate;
    const std::vector<W>& windows = result_->windows;
    py::dict columns = Columns<W>(
        windows, {{"t", [](const W& w) { return w.t_center_s; }},
                  {"offset_deg", [](const W& w) { return w.offset_deg; }},
                  {"sigma_deg", [](const W& w) { return w.sigma_deg; }},
                  {"grid_deg",
                   [](const W& w) { return w.grid_deg ? static_cast<double>(*w.grid_deg) : kNaN; }},
                  {"weight", [](const W& w) { return w.weight; }}});
    std::vector<bool> used;
    std::vector<std::string> role;
    std::vector<Eigen::Vector3d> bias;
    for (const W& window : windows) {
      used.push_back(window.used());
      role.push_back(WindowRoleLabel(window.role));
      bias.push_back(window.bias_rad_s);
    }
    columns["used"] = py::cast(used);
    columns["role"] = py::cast(role);
    columns["bias_rad_s"] = HandVectors(std::move(bias));
    return std::move(columns);
  }

  py::dict Summary() const {
    py::dict out;
    out["offset_observable"] = model_.offset_observable;
    out["t_begin_s"] = model_.t_begin_s();
    out["t_end_s"] = model_.t_end_s();
    out["gyro_unit"] = std::string(GyroUnitName(model_.read.gyro_unit));
    out["axes"] = model_.read.axes.ToString();
    const LegFrame& frame = model_.leg_frame;
    py::dict leg_frame;
    leg_frame["recorded"] = model_.leg_frame_recorded;
    leg_frame["turn"] = frame.TurnName();
    leg_frame["tilt_deg"] = frame.tilt_rad * kRadToDeg;
    leg_frame["forward_resolved"] = frame.forward_resolved;
    leg_frame["swing_skewness"] = frame.swing_skewness;
    leg_frame["up_resolved"] = frame.up_resolved;
    leg_frame["gravity_from"] = frame.gravity_from;
    leg_frame["gravity_alignment"] = frame.gravity_alignment;
    out["leg_frame"] = leg_frame;
    if (!from_file()) {
      const CalibrationResult& r = *result_;
      out["bias_mean_rad_s"] = std::vector<double>(r.bias_mean_rad_s.data(), r.bias_mean_rad_s.data() + 3);
      out["bias_sigma_rad_s"] =
          std::vector<double>(r.bias_sigma_rad_s.data(), r.bias_sigma_rad_s.data() + 3);
      out["bias_source"] = std::vector<std::string>(r.bias_source.begin(), r.bias_source.end());
      out["offset_drift_deg_per_h"] = r.offset_drift_deg_per_h;
      out["converged"] = r.solver.converged;
      out["reweightings"] = r.solver.reweightings;
    }
    return out;
  }

  // Computed: the JSON `shankcal calibrate --out` writes for the same run. Read back: the
  // file's text as it was read.
  void ToJson(const std::string& path) const {
    CheckOutputPath(path, "path", {});
    if (!from_file()) {
      WriteCalibrationJson(path, *result_, options_, run_);
      return;
    }
    AtomicFileWriter file(path);
    file.Write(text_);
    file.Commit();
  }

  py::array Apply(const DoubleArray& t_s, const DoubleArray& gyro) const {
    Recording leg;
    {
      py::gil_scoped_release release;
      const Recording sensor = RecordingFrom("apply", t_s, gyro, std::nullopt, CsvReadOptions{});
      leg = ApplyCalibration(sensor, model_);
    }
    return HandVectors(std::move(leg.gyro_rad_s));
  }

 private:
  std::shared_ptr<const CalibrationResult> result_;  // null when read from a file
  CalibrationOptions options_;
  RunInfo run_;
  CalibrationFile model_;  // what apply() takes: the model, and how its input was read
  std::string text_;       // read from a file: its text
};

// The accelerometer's still and walking seconds (estimators/axis_detection.h), from blocks
// of the arrays, so that the whole accelerometer is never copied.
internal::GravitySums GravityInBlocks(const std::string& name, const DoubleArray& t_s,
                                      const DoubleArray& gyro, const DoubleArray& accel,
                                      CsvReadOptions read) {
  read.keep_accel = true;
  constexpr std::size_t kBlock = 65536;
  const char* gyro_name = read.gyro_unit == GyroUnit::kDegPerSecond ? "gyro_deg_s" : "gyro_rad_s";
  const SampleArrays all = Samples(name, t_s, gyro, accel, gyro_name);
  internal::GravitySums sums;
  for (std::size_t begin = 0; begin < all.count; begin += kBlock) {
    SampleArrays block = all;
    block.count = std::min(kBlock, all.count - begin);
    block.t_s += begin;
    block.gyro += 3 * begin;
    block.accel_m_s2 += 3 * begin;
    sums.Add(internal::SumGravity(RecordingFromArrays(name, block, read)));
  }
  return sums;
}

// `run` is what the JSON records of the input: the file the arrays came from (or the
// call) and how it was read, for `shankcal apply` and `--options-from`.
PyCalibration CalibrateArrays(const std::string& name, const DoubleArray& t_s, const DoubleArray& gyro,
                        const std::optional<DoubleArray>& accel, const std::string& gyro_unit,
                        const std::string& axes, const py::dict& keywords, const RunInfo& run) {
  const CalibrationOptions options = OptionsFrom(keywords);
  CsvReadOptions read = ReadOptions(gyro_unit, axes, options.threads);
  read.keep_accel = false;  // the calibration uses the gyro only, as the CLI's does
  read.float32_gyro = true;  // and the rates in float32, as the CLI's holds them
  std::optional<CalibrationResult> result;
  {
    py::gil_scoped_release release;
    const Recording recording = RecordingFrom(name, t_s, gyro, accel, read);
    GridOptions grid_options;
    grid_options.threads = options.threads;
    const RecordingGrid gridded = GridRecording(name, recording, options.windows, grid_options);
    result = shankcal::Calibrate(recording, gridded.segmentation, gridded.grid, options);
    if (accel && result->offset_observable) {
      // Gravity for the leg frame's y sign, as the CLI reads it from slices of its file.
      result->leg_frame = internal::DecideLegFrame(
          {result->leg_frame.swing_skewness, result->leg_frame.walking_blocks},
          GravityInBlocks(name, t_s, gyro, *accel, read), result->leg_frame.tilt_rad);
    }
  }
  if (!result->offset_observable) {
    throw UnobservableError(name + ": " + result->unobservable_reason);
  }
  return PyCalibration(std::move(*result), options, run);
}

py::tuple Simulate(const ScenarioRequest& request, std::uint64_t seed) {
  const GaitScenario scenario = ResolveScenario(request);
  Simulation simulation;
  {
    py::gil_scoped_release release;
    simulation = SimulateGait(scenario, seed);
  }
  simulation.recording.source = scenario.name;
  SimulationTruth& truth = simulation.truth;
  py::dict truth_columns;
  std::vector<std::string> activity;
  for (const Activity a : truth.activity) activity.push_back(ActivityLabel(a));
  truth_columns["t"] = HandColumn(std::move(truth.t_s));
  truth_columns["offset_deg"] = HandColumn(std::move(truth.offset_deg));
  truth_columns["bias_rad_s"] = HandVectors(std::move(truth.bias_rad_s));
  truth_columns["activity"] = py::cast(activity);
  return py::make_tuple(RecordingTuple(std::move(simulation.recording)), truth_columns);
}

}  // namespace
}  // namespace shankcal::python

PYBIND11_MODULE(_shankcal, m) {
  using namespace shankcal;
  using namespace shankcal::python;
  m.doc() = "The C++ half of the shankcal package; use `import shankcal`.";

  // The library's errors, each a Python exception with the message the CLI prints (the
  // CLI adds "solver failure: " before a SolverError's, and so does this). The classes
  // live as long as the process: the handles are never released.
  static const py::handle input_error =
      py::exception<InputError>(m, "InputError", PyExc_ValueError).release();
  static const py::handle usage_error =
      py::exception<UsageError>(m, "UsageError", PyExc_ValueError).release();
  static const py::handle unobservable_error =
      py::exception<UnobservableError>(m, "UnobservableError", PyExc_RuntimeError).release();
  static const py::handle solver_error =
      py::exception<SolverError>(m, "SolverError", PyExc_RuntimeError).release();
  static const py::handle output_error =
      py::exception<OutputError>(m, "OutputError", PyExc_OSError).release();
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const UsageError& e) {
      PyErr_SetString(usage_error.ptr(), e.what());
    } catch (const UnobservableError& e) {
      PyErr_SetString(unobservable_error.ptr(), e.what());
    } catch (const SolverError& e) {
      PyErr_SetString(solver_error.ptr(), (std::string("solver failure: ") + e.what()).c_str());
    } catch (const OutputError& e) {
      PyErr_SetString(output_error.ptr(), e.what());
    }
  });

  py::class_<RunInfo>(m, "RunInfo")
      .def(py::init([](std::string input_path, const std::string& gyro_unit,
                       const std::string& axes, std::string command_line,
                       const std::string& time_unit, const std::string& columns,
                       double rate_hz, bool header, const std::string& nonfinite) {
             RunInfo run;
             run.input_path = std::move(input_path);
             // How the file was read, for `shankcal apply` and --options-from.
             run.read = ParseCsvReadOptions(
                 {gyro_unit, axes, time_unit, columns, rate_hz, header, nonfinite}, 1);
             run.command_line = std::move(command_line);
             return run;
           }),
           py::arg("input_path"), py::arg("gyro_unit"), py::arg("axes"), py::arg("command_line"),
           py::arg("time_unit") = "s", py::arg("columns") = "", py::arg("rate_hz") = 0.0,
           py::arg("header") = true, py::arg("nonfinite") = "refuse")
      .def_readwrite("command_line", &RunInfo::command_line);
  m.def("option_keywords", &OptionKeywords);
  m.def("read_csv", &ReadCsv, py::arg("path"), py::arg("gyro_unit"), py::arg("axes"),
        py::arg("threads"), py::arg("keep_accel"), py::arg("time_unit"), py::arg("columns"),
        py::arg("rate_hz"), py::arg("header"), py::arg("nonfinite"));
  m.def("grid", &Grid, py::arg("name"), py::arg("t_s"), py::arg("gyro"), py::arg("gyro_unit"),
        py::arg("axes"), py::arg("window_s"), py::arg("step_deg"), py::arg("threads"));
  m.def("calibrate", &CalibrateArrays, py::arg("name"), py::arg("t_s"), py::arg("gyro"),
        py::arg("accel").none(true), py::arg("gyro_unit"), py::arg("axes"), py::arg("keywords"),
        py::arg("run"));
  m.def("load_calibration", &PyCalibration::Load, py::arg("path"));
  m.def(
      "simulate",
      [](const std::string& scenario_path, double hours, std::uint64_t seed, double offset_deg,
         double drift_deg_per_h, int reseat_steps, const std::string& gait_model) {
        ScenarioRequest request;
        request.scenario_path = scenario_path;
        request.hours = hours;
        request.offset_initial_deg = offset_deg;
        request.offset_drift_deg_per_h = drift_deg_per_h;
        request.reseat_steps = reseat_steps;
        request.gait_model = gait_model;
        return Simulate(request, seed);
      },
      py::arg("scenario_path"), py::arg("hours"), py::arg("seed"), py::arg("offset_deg"),
      py::arg("drift_deg_per_h"), py::arg("reseat_steps"), py::arg("gait_model"));

  py::class_<PyCalibration>(m, "Calibration")
      .def("offset_deg", &PyCalibration::OffsetDeg, py::arg("t_s"))
      .def("sigma_deg", &PyCalibration::SigmaDeg, py::arg("t_s"))
      .def("bias_rad_s", &PyCalibration::BiasRadS, py::arg("t_s"))
      .def("steps", &PyCalibration::Steps)
      .def("windows", &PyCalibration::Windows)
      .def("summary", &PyCalibration::Summary)
      .def("to_json", &PyCalibration::ToJson, py::arg("path"))
      .def("apply", &PyCalibration::Apply, py::arg("t_s"), py::arg("gyro_rad_s"));
}
