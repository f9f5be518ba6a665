// sss_slam._core: the C++ library seen from Python (pybind11). The public, documented API is the
// package sss_slam (python/sss_slam/__init__.py), which wraps these functions with keyword
// arguments; this file converts types and releases the GIL during long stages.
//
// Arrays: waterfalls, canonical images and mosaics are numpy views of the C++ images (no copy),
// read-only, kept alive by the object that owns them. Trajectories, matches and loop closures are
// structured arrays (copies: the C++ layout is not a flat record).

#include <Python.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sss/core/huge_pages.h"
#include "sss/core/error.h"
#include "sss/core/pose.h"
#include "sss/eval/evaluate_run.h"
#include "sss/input/survey_source.h"
#include "sss/io/atomic_file.h"
#include "sss/io/survey_io.h"
#include "sss/pipeline/run.h"
#include "sss/pipeline/run_config.h"
#include "sss/pipeline/run_folder.h"
#include "sss/pipeline/simulation_folder.h"
#include "sss/report/evaluation_report.h"
#include "sss/sim/sim_config.h"
#include "sss/sim/simulator.h"

namespace py = pybind11;
using namespace sss;

namespace {

// Structured-array records.
struct NavRecord {
  std::int32_t swath, ping;
  double time_s, north_m, east_m, down_m, roll_rad, pitch_rad, yaw_rad, altitude_m, speed_mps;
};
struct MatchRecord {
  std::int32_t swath_a;
  double ping_a, bin_a;
  std::int32_t swath_b;
  double ping_b, bin_b, score;
};
struct ClosureRecord {
  std::int32_t swath_a, ping_a, swath_b, ping_b;
  double x_m, y_m, z_m, roll_rad, pitch_rad, yaw_rad;
  double sigma_x_m, sigma_y_m, sigma_z_m, sigma_roll_rad, sigma_pitch_rad, sigma_yaw_rad;
  std::int32_t matches;
  double disagreement_before_m, disagreement_after_m;
  char outcome[32];
};

py::array NavArray(const std::vector<Trajectory>& trajectories) {
  size_t n = 0;
  for (const Trajectory& t : trajectories) n += t.size();
  py::array_t<NavRecord> out(static_cast<py::ssize_t>(n));
  NavRecord* r = out.mutable_data();
  for (size_t s = 0; s < trajectories.size(); ++s)
    for (size_t p = 0; p < trajectories[s].size(); ++p) {
      const PingNav& nav = trajectories[s][p];
      *r++ = {static_cast<std::int32_t>(s), static_cast<std::int32_t>(p), nav.time_s, nav.position_m.x(),
              nav.position_m.y(), nav.position_m.z(), nav.rpy_rad.x(), nav.rpy_rad.y(), nav.rpy_rad.z(),
              nav.altitude_m, nav.speed_mps};
    }
  return out;
}

py::array MatchArray(const std::vector<PixelMatch>& matches) {
  py::array_t<MatchRecord> out(static_cast<py::ssize_t>(matches.size()));
  MatchRecord* r = out.mutable_data();
  for (const PixelMatch& m : matches) *r++ = {m.swath_a, m.ping_a, m.bin_a, m.swath_b, m.ping_b, m.bin_b, m.score};
  return out;
}

py::array ClosureArray(const std::vector<slam::LoopClosure>& closures) {
  py::array_t<ClosureRecord> out(static_cast<py::ssize_t>(closures.size()));
  ClosureRecord* r = out.mutable_data();
  for (const slam::LoopClosure& c : closures) {
    ClosureRecord rec{};
    rec.swath_a = c.swath_a, rec.ping_a = c.ping_a, rec.swath_b = c.swath_b, rec.ping_b = c.ping_b;
    const Eigen::Vector3d t = c.a_from_b.translation();
    const Eigen::Vector3d rpy = RollPitchYawFromRotation(c.a_from_b.linear());
    rec.x_m = t.x(), rec.y_m = t.y(), rec.z_m = t.z();
    rec.roll_rad = rpy.x(), rec.pitch_rad = rpy.y(), rec.yaw_rad = rpy.z();
    double* sigma[6] = {&rec.sigma_x_m, &rec.sigma_y_m, &rec.sigma_z_m,
                        &rec.sigma_roll_rad, &rec.sigma_pitch_rad, &rec.sigma_yaw_rad};
    for (int k = 0; k < 6; ++k) *sigma[k] = std::sqrt(std::max(0.0, c.covariance(k, k)));
    rec.matches = c.matches;
    rec.disagreement_before_m = c.disagreement_before_m;
    rec.disagreement_after_m = c.disagreement_after_m;
    const std::string outcome = slam::OutcomeName(c.outcome);
    std::strncpy(rec.outcome, outcome.c_str(), sizeof(rec.outcome) - 1);
    *r++ = rec;
  }
  return out;
}

// A read-only numpy view of `image` (rows x cols), kept alive by `owner`.
template <typename T>
py::array ImageView(const cv::Mat_<T>& image, py::handle owner) {
  py::array_t<T> a({static_cast<py::ssize_t>(image.rows), static_cast<py::ssize_t>(image.cols)},
                   {static_cast<py::ssize_t>(image.step[0]), static_cast<py::ssize_t>(sizeof(T))},
                   reinterpret_cast<const T*>(image.data), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::object JsonToPython(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// The survey and the run result, shared with the Python objects that view into them.
struct PySurvey {
  std::shared_ptr<const Survey> survey;
  std::vector<std::string> notes;  // of the conversion (read_survey)
};
struct PyRun {
  pipeline::RunResult result;
};
struct PyStageResult {  // single stages
  std::shared_ptr<const Survey> survey;
  pipeline::MatchStage match;
};
struct PyClosures {
  std::shared_ptr<const Survey> survey;
  pipeline::ClosureStage closures;
};

// Run config keys (sections matching, relative_pose, pose_graph) from (section, key, yaml
// value) triples; errors name the keyword argument.
void ApplyKeywordConfig(const std::vector<std::tuple<std::string, std::string, std::string>>& entries,
                        const pipeline::RunConfigTargets& targets) {
  for (const auto& [section, key, value] : entries)
    pipeline::ApplyRunConfigText(section + ":\n  " + key + ": " + value + "\n", "keyword argument " + key, targets);
}

input::SurveySource SourceFromDict(const py::dict& d) {
  input::SurveySource s;
  s.input = d["input"].cast<std::string>();
  s.trajectory = d["trajectory"].cast<std::string>();
  s.truth = d["truth"].cast<bool>();
  s.bins_per_side = d["bins_per_side"].cast<int>();
  s.xtf.frequency = d["frequency"].cast<std::string>();
  s.xtf.navigation = d["navigation"].cast<std::string>();
  s.xtf.altitude = d["altitude"].cast<std::string>();
  s.xtf.split = d["split"].cast<std::string>();
  s.xtf.max_turn_deg = d["max_turn_deg"].cast<double>();
  s.xtf.crs = d["crs"].cast<std::string>();
  if (s.bins_per_side < 0) throw InputError("", "bins_per_side", "expected 0 (keep) or more");
  return s;
}

pipeline::RunRequest RequestFromDict(const py::dict& d) {
  pipeline::RunRequest request;
  request.source = SourceFromDict(d);
  request.fix_files = d["fixes"].cast<std::vector<std::string>>();
  request.folder_fixes = d["folder_fixes"].cast<bool>();
  request.out = d["out"].cast<std::string>();
  request.keep_mosaics = d["keep_mosaics"].cast<bool>();
  request.keep_waterfalls = true;  // RunResult.survey's waterfalls stay viewable
  request.keep_canonical = true;   // and its canonical images
  pipeline::RunOptions& o = request.options;
  const std::string config_file = d["config"].cast<std::string>();
  const pipeline::RunConfigTargets targets{&o.matching, &o.relative, &o.graph};
  if (!config_file.empty()) pipeline::ApplyRunConfig(config_file, targets);
  ApplyKeywordConfig(d["options"].cast<std::vector<std::tuple<std::string, std::string, std::string>>>(), targets);
  o.front_end.seabed = d["seabed"].cast<std::string>();
  o.front_end.canonical.ground_bin_m = d["ground_bin_m"].cast<double>();
  o.front_end.canonical.masks.nadir_mask_bins = d["nadir_mask_bins"].cast<int>();
  o.front_end.canonical.masks.outer_mask_bins = d["outer_mask_bins"].cast<int>();
  o.mosaic.resolution_m = d["resolution_m"].cast<double>();
  if (!(o.mosaic.resolution_m > 0.0)) throw InputError("", "resolution_m", "expected a number > 0");
  o.oracle = d["oracle"].cast<bool>();
  o.loop_closures = d["loop_closures"].cast<bool>();
  o.mosaics = d["mosaics"].cast<bool>();
  o.threads = d["threads"].cast<int>();
  if (!d["depth_prior"].cast<bool>()) o.relative.depth_prior = false;
  if (d["batch"].cast<bool>()) o.graph.incremental = false;
  return request;
}

py::dict StageDict(const pipeline::StageTiming& t) {
  py::dict d;
  d["stage"] = t.name;
  d["seconds"] = t.seconds;
  d["cpu_s"] = t.cpu_s;
  d["peak_rss_mib"] = t.peak_rss_mib;
  d["summary"] = t.summary;
  return d;
}

// Callbacks into Python take the GIL; Ctrl-C (a pending signal) cancels at the next stage.
pipeline::RunCallbacks PythonCallbacks(const py::object& progress) {
  pipeline::RunCallbacks c;
  if (!progress.is_none())
    c.progress = [progress](const std::string& stage, double fraction) {
      py::gil_scoped_acquire gil;
      progress(stage, fraction);
    };
  c.cancel_requested = [] {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() == 0) return false;
    PyErr_Clear();  // the KeyboardInterrupt becomes Cancelled, raised when Run() unwinds
    return true;
  };
  return c;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "sss-slam C++ core (use the sss_slam package)";
  sss::UseHugePagesForLargeImages();  // as the CLI: fewer page faults on the large images
  PYBIND11_NUMPY_DTYPE(NavRecord, swath, ping, time_s, north_m, east_m, down_m, roll_rad, pitch_rad, yaw_rad,
                       altitude_m, speed_mps);
  PYBIND11_NUMPY_DTYPE(MatchRecord, swath_a, ping_a, bin_a, swath_b, ping_b, bin_b, score);
  PYBIND11_NUMPY_DTYPE(ClosureRecord, swath_a, ping_a, swath_b, ping_b, x_m, y_m, z_m, roll_rad, pitch_rad, yaw_rad,
                       sigma_x_m, sigma_y_m, sigma_z_m, sigma_roll_rad, sigma_pitch_rad, sigma_yaw_rad, matches,
                       disagreement_before_m, disagreement_after_m, outcome);

  // Errors: the library's one-line messages, by kind.
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<pipeline::Cancelled> cancelled(m, "Cancelled", PyExc_KeyboardInterrupt);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    } catch (const pipeline::Cancelled& e) {
      cancelled(e.what());
    }
  });

  py::class_<PySurvey>(m, "Survey")
      .def_property_readonly("name", [](const PySurvey& s) { return s.survey->name; })
      .def_property_readonly("notes", [](const PySurvey& s) { return s.notes; })
      .def_property_readonly("num_swaths", [](const PySurvey& s) { return s.survey->swaths.size(); })
      .def_property_readonly("num_pings", [](const PySurvey& s) { return s.survey->NumPings(); })
      .def_property_readonly("bins_per_side", [](const PySurvey& s) { return s.survey->sonar.bins_per_side; })
      .def_property_readonly("swath_names",
                             [](const PySurvey& s) {
                               std::vector<std::string> names;
                               for (const Swath& w : s.survey->swaths) names.push_back(w.name);
                               return names;
                             })
      .def("waterfall",
           [](py::object self, int swath) {
             const PySurvey& s = self.cast<const PySurvey&>();
             if (swath < 0 || swath >= static_cast<int>(s.survey->swaths.size()))
               throw py::index_error("swath " + std::to_string(swath) + " out of range");
             return ImageView(s.survey->swaths[swath].waterfall, self);
           })
      .def_property_readonly("navigation", [](const PySurvey& s) { return NavArray(LoggedNavigation(*s.survey)); })
      .def_property_readonly("truth_trajectory",
                             [](const PySurvey& s) -> py::object {
                               if (!s.survey->truth) return py::none();
                               return NavArray(s.survey->truth->trajectory);
                             })
      .def_property_readonly("origin", [](const PySurvey& s) -> py::object {
        if (!s.survey->origin) return py::none();
        return py::make_tuple(s.survey->origin->latitude_deg, s.survey->origin->longitude_deg,
                              s.survey->origin->height_m);
      });

  py::class_<PyRun>(m, "RunResult")
      .def_property_readonly("survey", [](const PyRun& r) { return PySurvey{r.result.survey, r.result.notes}; })
      .def_property_readonly("trajectory_dr", [](const PyRun& r) { return NavArray(r.result.dr); })
      .def_property_readonly("trajectory_slam", [](const PyRun& r) { return NavArray(r.result.corrected()); })
      .def_property_readonly("trajectory_slam_all",
                             [](const PyRun& r) -> py::object {
                               if (!r.result.every_ping) return py::none();
                               return NavArray({r.result.every_ping->nav});
                             })
      .def_property_readonly("matches", [](const PyRun& r) { return MatchArray(r.result.match.matches); })
      .def_property_readonly("loop_closures", [](const PyRun& r) { return ClosureArray(r.result.closures.problems); })
      .def("canonical_image",
           [](py::object self, int swath) {
             const PyRun& r = self.cast<const PyRun&>();
             const auto& c = r.result.match.matched.canonical;
             if (swath < 0 || swath >= static_cast<int>(c.size()))
               throw py::index_error("no canonical image for swath " + std::to_string(swath));
             return ImageView(c[swath].intensity, self);
           })
      .def("mosaic",
           [](py::object self, const std::string& which) -> py::object {
             const PyRun& r = self.cast<const PyRun&>();
             if (which != "dr" && which != "slam") throw py::value_error("mosaic: expected 'dr' or 'slam'");
             const auto& stage = which == "dr" ? r.result.mosaic_dr : r.result.mosaic_slam;
             if (!stage || !stage->mosaic) return py::none();
             return ImageView(stage->mosaic->intensity, self);
           })
      .def("mosaic_grid",
           [](const PyRun& r, const std::string& which) -> py::object {
             const auto& stage = which == "dr" ? r.result.mosaic_dr : r.result.mosaic_slam;
             if (!stage || !stage->mosaic) return py::none();
             const mosaic::GroundGrid& g = stage->mosaic->grid;
             py::dict d;
             d["north_max_m"] = g.north_max_m;
             d["east_min_m"] = g.east_min_m;
             d["resolution_m"] = g.resolution_m;
             d["rows"] = g.rows;
             d["cols"] = g.cols;
             return d;
           })
      .def_property_readonly("stages",
                             [](const PyRun& r) {
                               py::list l;
                               for (const pipeline::StageTiming& t : r.result.stages) l.append(StageDict(t));
                               return l;
                             })
      .def_property_readonly("ate_m",
                             [](const PyRun& r) -> py::object {
                               if (!r.result.ate_dr) return py::none();
                               py::dict d;
                               d["dr"] = r.result.ate_dr->rmse_m;
                               d["slam"] = r.result.ate_slam->rmse_m;
                               return d;
                             })
      .def_property_readonly("notes", [](const PyRun& r) { return r.result.notes; })
      .def_property_readonly("out", [](const PyRun& r) -> py::object {
        if (r.result.out.empty()) return py::none();
        return py::str(r.result.out);
      })
      .def_property_readonly("files_written", [](const PyRun& r) { return r.result.files_written; })
      .def_property_readonly("seconds", [](const PyRun& r) { return r.result.seconds; })
      .def_property_readonly("run_json", [](const PyRun& r) { return JsonToPython(pipeline::RunJson(r.result)); });

  py::class_<PyStageResult>(m, "MatchResult")
      .def_property_readonly("matches", [](const PyStageResult& s) { return MatchArray(s.match.matches); })
      .def_property_readonly("overlapping_pairs",
                             [](const PyStageResult& s) {
                               std::vector<std::pair<int, int>> pairs;
                               for (const auto& o : s.match.matched.overlapping_pairs)
                                 pairs.emplace_back(o.swath_a, o.swath_b);
                               return pairs;
                             })
      .def("canonical_image", [](py::object self, int swath) {
        const PyStageResult& s = self.cast<const PyStageResult&>();
        const auto& c = s.match.matched.canonical;
        if (swath < 0 || swath >= static_cast<int>(c.size()))
          throw py::index_error("no canonical image for swath " + std::to_string(swath));
        return ImageView(c[swath].intensity, self);
      });

  m.def("read_survey", [](const py::dict& source) {
    const input::SurveySource s = SourceFromDict(source);
    std::vector<std::string> notes;
    std::shared_ptr<const Survey> survey;
    {
      py::gil_scoped_release release;
      survey = std::make_shared<const Survey>(input::LoadSurvey(s, &notes));
    }
    return PySurvey{survey, notes};
  });

  m.def("run", [](const py::dict& request, const py::object& progress) {
    const pipeline::RunRequest r = RequestFromDict(request);
    const pipeline::RunCallbacks callbacks = PythonCallbacks(progress);
    auto out = std::make_unique<PyRun>();
    {
      py::gil_scoped_release release;
      out->result = pipeline::Run(r, callbacks);
    }
    return out;
  });

  // Single stages on a survey read by read_survey (along its logged navigation).
  m.def("match", [](const PySurvey& s, const py::dict& request) {
    pipeline::RunRequest r = RequestFromDict(request);
    auto out = std::make_unique<PyStageResult>();
    out->survey = s.survey;
    {
      py::gil_scoped_release release;
      r.options.matching.canonical = pipeline::ResolveCanonicalOptions(r.options.front_end, *s.survey);
      r.options.matching.threads = r.options.threads;
      if (const std::string e = r.options.matching.Check(); !e.empty()) throw InputError("", "", e);
      out->match = pipeline::MatchSwaths(*s.survey, LoggedNavigation(*s.survey), r.options);
    }
    return out;
  });

  py::class_<PyClosures>(m, "ClosureResult")
      .def_property_readonly("loop_closures", [](const PyClosures& c) { return ClosureArray(c.closures.problems); })
      .def_property_readonly("accepted", [](const PyClosures& c) { return c.closures.report.accepted; })
      .def_property_readonly("problems", [](const PyClosures& c) { return c.closures.report.problems; });

  m.def("relative_poses", [](const PySurvey& s, const PyStageResult& matched, const py::dict& request) {
    const pipeline::RunRequest r = RequestFromDict(request);
    auto out = std::make_unique<PyClosures>();
    out->survey = s.survey;
    {
      py::gil_scoped_release release;
      slam::RelativePoseOptions options = r.options.relative;
      options.threads = r.options.threads;
      out->closures = pipeline::EstimateClosures(matched.match.matches, LoggedNavigation(*s.survey), s.survey->sonar,
                                                 options);
    }
    return out;
  });

  m.def("pose_graph", [](const PySurvey& s, PyClosures& closures, const py::dict& request) {
    const pipeline::RunRequest r = RequestFromDict(request);
    pipeline::GraphStage graph;
    {
      py::gil_scoped_release release;
      const std::vector<Trajectory> dr = LoggedNavigation(*s.survey);
      const pipeline::LoadedFixes fixes = pipeline::LoadFixes(r.fix_files, *s.survey, r.source.xtf.crs);
      slam::PoseGraphOptions options = r.options.graph;
      options.threads = r.options.threads;
      graph = pipeline::SolveGraph(dr, &closures.closures, fixes.fixes, options);
    }
    return NavArray(graph.corrected);
  });

  m.def("config_keys", [] {
    pipeline::RunOptions o;
    std::vector<std::tuple<std::string, std::string, std::string, std::string, std::string>> out;
    for (const pipeline::RunConfigKey& k : pipeline::RunConfigKeys({&o.matching, &o.relative, &o.graph}))
      out.emplace_back(k.section, k.key, k.value, k.type, k.doc);
    return out;
  });

  m.def("simulate", [](const std::string& preset, py::object seed, const std::string& config, const std::string& out,
                       bool previews, int threads) {
    const std::vector<std::string> names = sim::PresetNames();
    if (std::find(names.begin(), names.end(), preset) == names.end())
      throw InputError("", "preset", "unknown preset '" + preset + "'");
    sim::SimulatorOptions options = sim::PresetOptions(preset);
    if (!config.empty()) sim::ApplySimulatorConfig(config, options);
    if (!seed.is_none()) options.seed = seed.cast<std::uint64_t>();
    options.threads = threads;
    if (const std::string error = options.Check(); !error.empty()) throw InputError(config, "", error);
    std::shared_ptr<Survey> survey;
    {
      py::gil_scoped_release release;
      sim::SimulationResult result = sim::Simulate(options);
      if (!out.empty()) pipeline::WriteSimulationFolder(result, options, out, {previews, 1600});
      survey = std::make_shared<Survey>(std::move(result.survey));
    }
    return PySurvey{survey, {}};
  });

  m.def("evaluate", [](const std::string& run_dir, const py::dict& o, bool write, bool report) {
    eval::EvaluateOptions options;
    options.truth = o["truth"].cast<std::string>();
    options.reference = o["reference"].cast<std::string>();
    options.annotations = o["annotations"].cast<std::string>();
    options.rpe.segment_length_m = o["segment_length_m"].cast<double>();
    options.match.correct_distance_m = o["correct_distance_m"].cast<double>();
    eval::RunEvaluation e;
    std::string report_note;
    {
      py::gil_scoped_release release;
      e = eval::EvaluateRun(run_dir, options);
      if (write) io::WriteFileAtomically(std::filesystem::path(run_dir) / "metrics.json", e.metrics.dump(1) + "\n");
      if (write && report) report_note = report::WriteEvaluationReport(run_dir, e.metrics, e.reference, e.dr, e.slam, "");
    }
    return py::make_tuple(JsonToPython(e.metrics), report_note);
  });

  m.def("presets", [] { return sim::PresetNames(); });
}
