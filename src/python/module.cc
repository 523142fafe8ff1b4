// phrisim._phrisim: the C++ side of the `phrisim` Python package (phrisim/__init__.py holds
// the Python side). Thin: it converts between Python and the C++ calls listed in
// docs/python.md, and releases the GIL while C++ runs.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <mutex>
#include <thread>
#include <tuple>

#include "common/error.h"
#include "human_models/ioc.h"
#include "python/env_core.h"
#include "runner/from_scenario.h"
#include "runner/runner.h"
#include "scenario/ioc_fit_file.h"
#include "sim/mujoco/mujoco_scene.h"
#include "sim/trajectory_table.h"

namespace py = pybind11;

namespace phrisim {
namespace {

// The UR5 scene, loaded once and shared (immutable) by every run and Env of the process.
std::shared_ptr<const MujocoScene> shared_ur5() {
  static std::mutex mu;
  static std::shared_ptr<const MujocoScene> scene;
  std::lock_guard lock(mu);
  if (!scene) scene = load_ur5_scene();
  return scene;
}

bool needs_ur5(const LoadedScenario& file) {
  for (const ScenarioPoint& p : file.points)
    if (p.scenario.sim.engine == "mujoco") return true;
  return false;
}

// A loaded scenario file (all its sweep points), or one point of it.
struct PyScenario {
  std::shared_ptr<const LoadedScenario> file;

  const ScenarioPoint& only_point(const char* what) const {
    if (file->points.size() != 1)
      throw py::value_error(std::string(what) + " takes one point; " + file->path + " has " +
                            std::to_string(file->points.size()) + " (pick one: sc[i])");
    return file->points[0];
  }
};

PyScenario load(const std::string& path, const std::vector<std::string>& overrides) {
  py::gil_scoped_release nogil;
  return {std::make_shared<const LoadedScenario>(load_scenario(path, overrides))};
}

PyScenario loads(const std::string& text, const std::string& path,
                 const std::vector<std::string>& overrides) {
  py::gil_scoped_release nogil;
  return {std::make_shared<const LoadedScenario>(load_scenario_text(text, path, overrides))};
}

PyScenario point_of(const PyScenario& sc, long i) {
  const long n = static_cast<long>(sc.file->points.size());
  if (i < 0) i += n;
  if (i < 0 || i >= n) throw py::index_error("scenario point " + std::to_string(i));
  auto one = std::make_shared<LoadedScenario>();
  one->name = sc.file->name;
  one->path = sc.file->path;
  one->points = {sc.file->points[static_cast<size_t>(i)]};
  return {std::move(one)};
}

// A simulated point before conversion: the outcome and the trajectory in memory.
struct PointRun {
  PointOutcome outcome;
  std::unique_ptr<TrajectoryTable> table;
  std::vector<std::pair<std::string, std::string>> sweep_values;
  std::exception_ptr error;  // what a worker thread caught, rethrown in the caller's
};

// Hands the samples to a table that outlives the sink simulate_point owns.
class ForwardingSink : public TrajectorySink {
 public:
  explicit ForwardingSink(TrajectorySink& to) : to_(to) {}
  void write(const Sample& s) override { to_.write(s); }

 private:
  TrajectorySink& to_;
};

PointRun simulate(const ScenarioPoint& p, const RunOptions& opt) {
  PointRun run;
  run.sweep_values = p.sweep_values;
  const Scenario& sc = p.scenario;
  const size_t rows = static_cast<size_t>(std::lround(sc.sim.duration / sc.output_dt())) + 1;
  run.outcome = simulate_point(p, opt,
                               [&](const TrajectoryColumns& cols) {
                                 run.table = std::make_unique<TrajectoryTable>(cols, rows);
                                 return std::make_unique<ForwardingSink>(*run.table);
                               },
                               {});
  return run;
}

// A numpy array owning `v`'s buffer (no copy).
py::array_t<double> owning_array(std::vector<double>&& v) {
  auto* owner = new std::vector<double>(std::move(v));
  py::capsule release(owner, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>({owner->size()}, {sizeof(double)}, owner->data(), release);
}

// (ok, status, reason, folder, sweep values, {column: array}, summary JSON text); the Python
// side makes the Result.
py::tuple to_python(PointRun&& run) {
  py::dict trajectory;
  if (run.table) {
    const std::vector<std::string> header = run.table->header();
    std::vector<std::vector<double>> columns = run.table->take_columns();
    for (size_t j = 0; j < header.size(); ++j)
      trajectory[py::str(header[j])] = owning_array(std::move(columns[j]));
  }
  const PointOutcome& o = run.outcome;
  const bool diverged = o.summary.contains("status") && o.summary["status"] == "diverged";
  const std::string status = o.ok            ? "ok"
                             : o.interrupted ? "interrupted"
                             : diverged      ? "diverged"
                                             : "failed";
  return py::make_tuple(o.ok, status, o.reason, o.folder, run.sweep_values, trajectory,
                        o.summary.dump());
}

py::list run_points(const PyScenario& sc, int jobs, bool stepped) {
  const LoadedScenario& file = *sc.file;
  std::vector<PointRun> runs(file.points.size());
  {
    py::gil_scoped_release nogil;
    RunOptions opt;
    opt.stepped = stepped;
    if (needs_ur5(file)) opt.ur5 = shared_ur5();
    // A small pool: workers take points in order.
    std::atomic<size_t> next{0};
    auto work = [&] {
      for (size_t i; (i = next++) < runs.size();) {
        try {
          runs[i] = simulate(file.points[i], opt);
        } catch (...) {
          runs[i].error = std::current_exception();
        }
      }
    };
    const size_t workers = std::min<size_t>(std::max(jobs, 1), runs.size());
    std::vector<std::thread> pool;
    for (size_t w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
  }
  for (const PointRun& r : runs)
    if (r.error) std::rethrow_exception(r.error);
  py::list out;
  for (PointRun& r : runs) out.append(to_python(std::move(r)));
  return out;
}

// `gains --json`: the controller object, or for a sweep a list of {folder, controller}.
std::string gains_json(const PyScenario& sc) {
  py::gil_scoped_release nogil;
  const LoadedScenario& file = *sc.file;
  nlohmann::json all = nlohmann::json::array();
  for (const ScenarioPoint& p : file.points) {
    const ControllerGains g = solve_scenario_gains(p.scenario, scenario_game(p.scenario));
    if (!file.has_sweep) return controller_json(g).dump();
    all.push_back({{"folder", p.folder}, {"controller", controller_json(g)}});
  }
  return all.dump();
}

py::array_t<double> matrix_array(const Mat& m) {
  py::array_t<double> a({m.rows(), m.cols()});
  auto w = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) w(i, j) = m(i, j);
  return a;
}

py::array_t<double> vector_array(const Vec& v) {
  return owning_array(std::vector<double>(v.data(), v.data() + v.size()));
}

// `phrisim ioc`: the fit's fields, and `yaml`, the fit file the CLI writes.
py::dict ioc(const std::string& csv, const PyScenario& sc) {
  const ScenarioPoint& p = sc.only_point("ioc");
  IocFit fit;
  std::string yaml;
  {
    py::gil_scoped_release nogil;
    fit = fit_ioc_from_csv(csv, p.scenario);
    yaml = ioc_fit_to_yaml(fit);
  }
  py::dict d;
  d["game"] = to_string(fit.game);
  d["alpha"] = fit.alpha;
  d["gain"] = matrix_array(fit.gain);
  d["setpoint"] = vector_array(fit.setpoint);
  py::list schedule;
  for (const auto& [t, s] : fit.setpoint_schedule)
    schedule.append(py::make_tuple(t, vector_array(s)));
  d["setpoint_schedule"] = schedule;
  d["Qhh"] = matrix_array(fit.Qhh);
  d["Rh"] = matrix_array(fit.Rh);
  d["Qhh_std_error"] = matrix_array(fit.Qhh_std_error);
  d["Rh_std_error"] = matrix_array(fit.Rh_std_error);
  d["K_r"] = matrix_array(fit.K_r);
  d["K_r_source"] = fit.K_r_source;
  d["normalised"] = fit.normalised;
  d["gain_residual"] = fit.gain_residual;
  d["weight_residual"] = fit.weight_residual;
  d["condition"] = fit.condition;
  d["reproduced_gain_error"] = fit.reproduced_gain_error;
  d["samples"] = fit.samples;
  d["yaml"] = yaml;
  return d;
}

// phrisim.Env's C++ base: reset and step convert EnvCore's sample to Gymnasium's tuples.
// step is the per-step hot path, so it builds its objects with the Python and NumPy C APIs
// (interned keys, no temporary shape vectors): a UR5 step costs only a few microseconds.
class PyEnv {
 public:
  explicit PyEnv(const PyScenario& sc) {
    const ScenarioPoint& p = sc.only_point("Env");
    std::shared_ptr<const MujocoScene> ur5;
    if (p.scenario.sim.engine == "mujoco") ur5 = shared_ur5();
    core_ = std::make_unique<EnvCore>(p.scenario, std::move(ur5));
    u_ = Vec::Zero(core_->dof());
  }

  int dof() const { return core_->dof(); }

  py::tuple reset(std::optional<uint64_t> seed) {
    {
      py::gil_scoped_release nogil;
      core_->reset(seed);
    }
    return py::make_tuple(observation(), info());
  }

  py::object step(py::handle u_r) {
    read_action(u_r);
    EnvCore::StepResult r;
    {
      py::gil_scoped_release nogil;
      r = core_->step(u_);
    }
    py::object inf = info();
    if (r.terminated) py::reinterpret_borrow<py::dict>(inf)["reason"] = core_->reason();
    PyObject* t = PyTuple_New(5);
    if (!t) throw py::error_already_set();
    PyTuple_SET_ITEM(t, 0, observation().release().ptr());
    PyTuple_SET_ITEM(t, 1, PyFloat_FromDouble(r.reward));
    PyTuple_SET_ITEM(t, 2, py::bool_(r.terminated).release().ptr());
    PyTuple_SET_ITEM(t, 3, py::bool_(r.truncated).release().ptr());
    PyTuple_SET_ITEM(t, 4, inf.release().ptr());
    return py::reinterpret_steal<py::object>(t);
  }

 private:
  // The action into u_: a float64 contiguous array is read in place, anything else (a list,
  // a scalar in 1 DOF, another dtype) through numpy's conversion.
  void read_action(py::handle u_r) {
    const int n = core_->dof();
    PyObject* o = u_r.ptr();
    if (PyArray_Check(o)) {
      auto* a = reinterpret_cast<PyArrayObject*>(o);
      if (PyArray_TYPE(a) == NPY_DOUBLE && PyArray_IS_C_CONTIGUOUS(a) && PyArray_SIZE(a) == n) {
        std::memcpy(u_.data(), PyArray_DATA(a), sizeof(double) * static_cast<size_t>(n));
        return;
      }
    }
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(u_r);
    if (!a) throw py::value_error("step: u_r must be a sequence of numbers");
    if (a.size() != n)
      throw py::value_error("step: u_r has " + std::to_string(a.size()) + " values, the " +
                            "action space " + std::to_string(n));
    std::copy(a.data(), a.data() + n, u_.data());
  }

  static py::object new_vector(const double* a, Eigen::Index na, const double* b = nullptr,
                               Eigen::Index nb = 0) {
    npy_intp size = na + nb;
    PyObject* arr = PyArray_SimpleNew(1, &size, NPY_DOUBLE);
    if (!arr) throw py::error_already_set();
    auto* d = static_cast<double*>(PyArray_DATA(reinterpret_cast<PyArrayObject*>(arr)));
    std::memcpy(d, a, sizeof(double) * static_cast<size_t>(na));
    if (nb) std::memcpy(d + na, b, sizeof(double) * static_cast<size_t>(nb));
    return py::reinterpret_steal<py::object>(arr);
  }
  static py::object new_vector(const Vec& v) { return new_vector(v.data(), v.size()); }

  // What the robot sees: z = [dx; v] and the measured force.
  py::object observation() const {
    const Sample& s = core_->sample();
    return new_vector(s.z.data(), s.z.size(), s.f_meas.data(), s.f_meas.size());
  }

  py::object info() const {
    // Interned once, never freed (they may outlive the module's objects at exit).
    static PyObject* const keys[] = {PyUnicode_InternFromString("t"),
                                     PyUnicode_InternFromString("u_r_controller"),
                                     PyUnicode_InternFromString("u_h")};
    const Sample& s = core_->sample();
    py::object d = py::reinterpret_steal<py::object>(PyDict_New());
    if (!d) throw py::error_already_set();
    const py::object values[] = {py::reinterpret_steal<py::object>(PyFloat_FromDouble(s.t)),
                                 new_vector(s.u_r), new_vector(s.u_h)};
    for (size_t i = 0; i < 3; ++i)
      if (!values[i] || PyDict_SetItem(d.ptr(), keys[i], values[i].ptr()) != 0)
        throw py::error_already_set();
    return d;
  }

  std::unique_ptr<EnvCore> core_;
  Vec u_;
};

// The benchmark's baseline: `steps` steps of EnvCore from C++, each with the controller's
// own effort (what Env.step does minus Python). Returns (wall s, CPU s, a checksum).
std::tuple<double, double, double> time_core_steps(const PyScenario& sc, long steps) {
  const ScenarioPoint& p = sc.only_point("_time_core_steps");
  py::gil_scoped_release nogil;
  std::shared_ptr<const MujocoScene> ur5;
  if (p.scenario.sim.engine == "mujoco") ur5 = shared_ur5();
  EnvCore core(p.scenario, std::move(ur5));
  core.reset(std::nullopt);
  Vec u = Vec::Zero(core.dof());
  double obs_sum = 0;
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  for (long k = 0; k < steps; ++k) {
    if (!core.running()) core.reset(std::nullopt);
    u = core.sample().u_r;
    const EnvCore::StepResult r = core.step(u);
    obs_sum += r.reward + core.sample().z(0) + core.sample().f_meas(0);
  }
  const double cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return {wall, cpu, obs_sum};  // the sum keeps the loop's reads
}

}  // namespace
}  // namespace phrisim

PYBIND11_MODULE(_phrisim, m) {
  using namespace phrisim;
  m.doc() = "phrisim's C++ side; use the `phrisim` package.";
  if (_import_array() < 0) throw py::error_already_set();  // NumPy's C API (Env.step)

  // C++ errors as the package's exceptions (defined in phrisim/__init__.py, which parses the
  // location out of the CLI's message "FILE:LINE:COL: error: WHAT").
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(py::module_::import("phrisim").attr("ScenarioError").ptr(), e.what());
    } catch (const RunError& e) {
      PyErr_SetString(py::module_::import("phrisim").attr("RunError").ptr(), e.what());
    }
  });

  py::class_<PyScenario>(m, "Scenario")
      .def_property_readonly("name", [](const PyScenario& s) { return s.file->name; })
      .def_property_readonly("path", [](const PyScenario& s) { return s.file->path; })
      .def_property_readonly("has_sweep", [](const PyScenario& s) { return s.file->has_sweep; })
      .def_property_readonly("sweep_keys", [](const PyScenario& s) { return s.file->sweep_keys; })
      .def_property_readonly("folders",
                             [](const PyScenario& s) {
                               std::vector<std::string> f;
                               for (const ScenarioPoint& p : s.file->points) f.push_back(p.folder);
                               return f;
                             })
      .def_property_readonly(
          "resolved_yaml",
          [](const PyScenario& s) { return s.only_point("resolved_yaml").resolved_yaml(); })
      .def_property_readonly("dof",
                             [](const PyScenario& s) { return s.file->points[0].scenario.dof(); })
      .def_property_readonly(
          "engine", [](const PyScenario& s) { return s.file->points[0].scenario.sim.engine; })
      .def("__len__", [](const PyScenario& s) { return s.file->points.size(); })
      .def("__getitem__", &point_of);

  m.def("_load", &load);
  m.def("_loads", &loads);
  m.def("_run_points", &run_points);
  m.def("_gains_json", &gains_json);
  m.def("_ioc", &ioc);
  m.def("_time_core_steps", &time_core_steps);

  py::class_<PyEnv>(m, "_Env")
      .def(py::init<const PyScenario&>())
      .def_property_readonly("dof", &PyEnv::dof)
      .def("_reset", &PyEnv::reset)
      .def("step", &PyEnv::step, py::arg("u_r"));
}
