// The compiled half of the Python package `bfsim` (python/bfsim/__init__.py is the other half):
// scenarios, models, states with numpy views, stepping without the GIL, whole runs through the
// library's run_scenario, and control laws written in Python.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bfsim/app/report.hpp"
#include "bfsim/app/run.hpp"
#include "bfsim/control/law.hpp"
#include "bfsim/io/metric_columns.hpp"
#include "bfsim/io/run_folder.hpp"
#include "bfsim/io/summary.hpp"
#include "bfsim/formation/formation.hpp"
#include "bfsim/model/model.hpp"
#include "bfsim/sim/state.hpp"
#include "bfsim/sim/step.hpp"
#include "bfsim/core/error.hpp"
#include "bfsim/scenario/scenario.hpp"
#include "bfsim/scenario/validate.hpp"
#include "bfsim/version.hpp"

namespace py = pybind11;

namespace {

using bfsim::Vec3;

std::vector<bfsim::Override> to_overrides(const std::vector<std::string>& sets) {
  std::vector<bfsim::Override> o;
  o.reserve(sets.size());
  for (const std::string& s : sets) o.push_back({s});
  return o;
}

// A copy of n vectors of 3 doubles as a numpy array of shape (n, 3).
py::array_t<double> vec3_array(const std::vector<Vec3>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  double* out = a.mutable_data();
  for (std::size_t i = 0; i < v.size(); ++i) {
    for (int k = 0; k < 3; ++k) out[3 * i + k] = v[i][k];
  }
  return a;
}

// A 1-D numpy array that takes over a vector's storage (no copy).
py::array_t<double> take_vector(std::vector<double>&& v, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<double>(std::move(v));
  py::capsule free_it(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>(shape, owned->data(), free_it);
}

// ---- control laws written in Python -------------------------------------------------------

// While run_model simulates on this thread: where a law's KeyboardInterrupt is kept, so that the
// run ends `interrupted` with its folder written (bfsim::Interrupted) and the same
// KeyboardInterrupt is raised after. Null elsewhere (step): the KeyboardInterrupt propagates.
thread_local std::optional<py::error_already_set>* law_interrupt = nullptr;

class KeepLawInterrupt {
 public:
  explicit KeepLawInterrupt(std::optional<py::error_already_set>* slot) : outer_(std::exchange(law_interrupt, slot)) {}
  ~KeepLawInterrupt() { law_interrupt = outer_; }
  KeepLawInterrupt(const KeepLawInterrupt&) = delete;
  KeepLawInterrupt& operator=(const KeepLawInterrupt&) = delete;

 private:
  std::optional<py::error_already_set>* outer_;
};

// A ControlLaw that calls `obj.command(slot, measurements, t)`. The simulation runs without the
// GIL; each call takes it for the time of the Python call.
class PyLaw final : public bfsim::ControlLaw {
 public:
  PyLaw(py::object obj, int d) : obj_(std::move(obj)), d_(d) { command_ = obj_.attr("command"); }
  ~PyLaw() override {
    py::gil_scoped_acquire gil;
    command_ = py::object();
    obj_ = py::object();
  }
  PyLaw(const PyLaw&) = delete;
  PyLaw& operator=(const PyLaw&) = delete;

  Vec3 command(int slot, std::span<const bfsim::Measurement> measured, double t) const override {
    py::gil_scoped_acquire gil;
    py::list ms(measured.size());
    for (std::size_t k = 0; k < measured.size(); ++k) {
      const bfsim::Measurement& m = measured[k];
      py::object g = m.g ? py::object(bearing(m.g->g())) : py::object(py::none());
      ms[k] = py::make_tuple(m.neighbour, std::move(g), bearing(m.g_star.g()));
    }
    py::object r;
    try {
      r = command_(slot, std::move(ms), t);
    } catch (py::error_already_set& e) {
      if (!law_interrupt || !e.matches(PyExc_KeyboardInterrupt)) throw;
      law_interrupt->emplace(std::move(e));
      throw bfsim::Interrupted();
    }
    const auto u = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(r);
    if (!u || u.ndim() != 1 || (u.shape(0) != d_ && u.shape(0) != 3)) {
      throw py::value_error("bfsim: a law's command() must return a vector of length " +
                            std::to_string(d_) + (d_ == 3 ? "" : " or 3"));
    }
    Vec3 out = Vec3::Zero();
    for (py::ssize_t k = 0; k < u.shape(0); ++k) out[k] = u.data()[k];
    return out;
  }

  const py::object& object() const { return obj_; }

 private:
  py::array_t<double> bearing(const Vec3& g) const {
    py::array_t<double> a(d_);
    double* p = a.mutable_data();
    for (int k = 0; k < d_; ++k) p[k] = g[k];
    return a;
  }

  py::object obj_;
  py::object command_;
  int d_;
};

// What `bind(info)` receives: design data only, never a position.
py::object design_info(const bfsim::Model& m) {
  const bfsim::LawDesign ld = bfsim::law_design(m.scenario, m.formation);
  py::dict info;
  info["d"] = ld.dimension;
  info["n"] = m.formation.n;
  info["followers"] = ld.followers;
  py::list U;
  for (const Vec3& u : ld.U) {
    py::array_t<double> a(ld.dimension);
    for (int k = 0; k < ld.dimension; ++k) a.mutable_data()[k] = u[k];
    a.attr("setflags")(py::arg("write") = false);
    U.append(a);
  }
  info["U"] = U;
  info["law"] = m.scenario.controller.law;
  info["a"] = ld.controller.a;
  info["b"] = ld.controller.b;
  info["h"] = ld.controller.h;
  info["T"] = ld.controller.T;
  info["tick"] = ld.controller.tick;
  return py::module_::import("types").attr("SimpleNamespace")(**info);
}

// ---- Model and State -------------------------------------------------------------------------

struct PyModel {
  std::shared_ptr<const bfsim::Model> m;
  py::object law;  // the Python law object, or None
};

PyModel make_py_model(bfsim::Scenario sc, const py::object& law, bool allow_nonunique,
                      std::optional<std::uint64_t> seed) {
  if (seed) sc.seed = *seed;
  bfsim::ModelOptions opt;
  opt.allow_nonunique = allow_nonunique;
  if (!law.is_none()) {
    if (!py::hasattr(law, "command")) throw py::type_error("bfsim: a law needs a command(slot, measurements, t) method");
    opt.law = std::make_shared<PyLaw>(law, sc.dimension);
  }
  PyModel pm{std::make_shared<const bfsim::Model>(bfsim::make_model(std::move(sc), opt)), law};
  if (!law.is_none() && py::hasattr(law, "bind")) law.attr("bind")(design_info(*pm.m));
  return pm;
}

// The lock that one stepping thread holds (two threads stepping one State would race; they wait
// for each other instead), and which thread holds it.
struct StepLock {
  std::mutex mu;
  std::atomic<std::thread::id> owner{};
};

// Holds a State's StepLock for one step call. Taken with the GIL released, so a thread waiting
// for it never blocks a Python law running in the thread that holds it.
class Stepping {
 public:
  explicit Stepping(StepLock& l) : l_(l), lock_(l.mu) { l_.owner = std::this_thread::get_id(); }
  ~Stepping() { l_.owner = std::thread::id(); }
  Stepping(const Stepping&) = delete;
  Stepping& operator=(const Stepping&) = delete;

 private:
  StepLock& l_;
  std::lock_guard<std::mutex> lock_;
};

// A State and its StepLock.
struct PyState {
  bfsim::State s;
  std::unique_ptr<StepLock> lock = std::make_unique<StepLock>();

  explicit PyState(bfsim::State state) : s(std::move(state)) {}
  // A law called by step() on this thread reaching for the State being stepped would wait for the
  // lock its own thread holds, forever: refused. (The State is mid-tick then, not a State a copy
  // could continue from.)
  void refuse_own_step(const std::string& who) const {
    if (lock->owner.load() == std::this_thread::get_id()) {
      throw std::runtime_error(who + ": this State is being stepped (by the step() that called the law); "
                               "copy or step it between steps");
    }
  }
  PyState copy() const {
    refuse_own_step("bfsim.State.copy");
    py::gil_scoped_release nogil;
    std::lock_guard<std::mutex> l(lock->mu);
    return PyState(s);
  }
};

// Ctrl-C while C++ runs without the GIL: the main thread's Python signal handlers, polled.
// Returns the Python error they raised (KeyboardInterrupt), if any. Called without the GIL.
std::optional<py::error_already_set> poll_signals() {
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() == 0) return std::nullopt;
  return py::error_already_set();
}

// The State's own Model (its id, not its size: a State of another model of as many robots does not
// fit either), checked here for a Python error before bfsim::step's own check.
void check_fits(const PyModel& pm, const PyState& st) {
  if (st.s.model_id() != pm.m->id) {
    throw py::value_error("bfsim.step: the state was made for another model than this one ('" +
                          pm.m->scenario.name + "', " + std::to_string(pm.m->formation.n) +
                          " robots): step a State with the Model it was made from");
  }
}

// A read-only (n, 3) view of one of the state's vectors; `self` (the Python State) is its base.
py::array view(py::object self, std::vector<Vec3>& v) {
  py::array a(py::dtype::of<double>(), {static_cast<py::ssize_t>(v.size()), py::ssize_t{3}},
              {py::ssize_t{3 * sizeof(double)}, py::ssize_t{sizeof(double)}}, v.empty() ? nullptr : v.data()->data(),
              self);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// ---- whole runs ----------------------------------------------------------------------------

struct RunResult {
  std::string summary_json;
  std::vector<double> t;                      // per tick
  std::vector<std::vector<double>> metrics;   // per metric_columns() entry, per tick
  std::vector<bool> present;                  // the entries the run has (metrics.csv's columns)
  std::vector<double> rec_t, rec;             // per record; rec: [record][robot][9]
  int n = 0;
};

RunResult run_model(const PyModel& pm, const std::string& out, bool force) {
  RunResult r;
  const bfsim::Model& m = *pm.m;
  r.n = m.formation.n;
  r.present = bfsim::metric_columns_present(m.scenario);
  r.metrics.resize(r.present.size());
  bfsim::RunOptions ro;
  ro.out = out;
  ro.force = force;
  // Ctrl-C stops the run as it stops the CLI's (status `interrupted`, the folder written), then
  // raises KeyboardInterrupt.
  std::atomic<bool> stop{false};
  std::optional<py::error_already_set> interrupted;
  ro.stop = &stop;
  ro.on_progress = [&](double, double) {
    if (!interrupted && (interrupted = poll_signals())) stop = true;
  };
  // The recorder's rows: metrics every tick, the trajectory every record_every ticks and the last;
  // a tick that failed numerically is not recorded.
  auto observer = [&r](const bfsim::Model& mm, const bfsim::State& s) {
    if (!s.events.empty() && s.events.front().kind == bfsim::EventKind::numerical_failure) return;
    const long k = s.tick - 1;
    const double t = mm.tick_time(k);
    r.t.push_back(t);
    for (std::size_t c = 0; c < r.present.size(); ++c) {
      if (r.present[c]) r.metrics[c].push_back(bfsim::metric_columns()[c].value(s));
    }
    if (k % mm.scenario.record_every == 0 || k == mm.ticks) {
      r.rec_t.push_back(t);
      for (int i = 0; i < mm.formation.n; ++i) {
        for (const Vec3* v : {&s.p_W[i], &s.v_W[i], &s.u[i]}) r.rec.insert(r.rec.end(), v->data(), v->data() + 3);
      }
    }
  };
  bfsim::Summary s;
  std::optional<py::error_already_set> in_law;  // a KeyboardInterrupt the law raised
  {
    py::gil_scoped_release nogil;
    const KeepLawInterrupt keep(&in_law);
    try {
      s = bfsim::run_scenario(m, ro, observer);
    } catch (const bfsim::Interrupted&) {
      if (!in_law) throw;  // at tick 0 no tick stands, so nothing was written: only raised below
    }
  }
  if (interrupted) throw *interrupted;
  if (in_law) throw *in_law;
  r.summary_json = bfsim::summary_json(m, s);
  return r;
}

// A run's metrics as Python sees them: t and every metrics.csv column it has (`present`, per
// metric_columns() entry), by name, each an array of one value per tick.
py::dict metrics_dict(std::vector<double> t, std::vector<std::vector<double>> columns,
                      const std::vector<bool>& present) {
  const auto ticks = static_cast<py::ssize_t>(t.size());
  py::dict d;
  d["t"] = take_vector(std::move(t), {ticks});
  const auto& table = bfsim::metric_columns();
  for (std::size_t c = 0; c < table.size(); ++c) {
    if (present[c]) d[table[c].name] = take_vector(std::move(columns[c]), {ticks});
  }
  return d;
}

}  // namespace

PYBIND11_MODULE(_bfsim, mod) {
  mod.doc() = "bfsim's compiled core (use the package `bfsim`)";
  mod.attr("__version__") = bfsim::kVersion;

  // InputError: a Python exception (a ValueError) with the C++ error's fields.
  // Held for the life of the process (never destroyed after the interpreter is gone).
  static auto* input_error = new py::exception<bfsim::InputError>(mod, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const bfsim::InputError& e) {
      py::object err = py::reinterpret_borrow<py::object>(input_error->ptr())(e.what());
      err.attr("file") = e.where().file;
      err.attr("line") = e.where().line;
      err.attr("column") = e.where().column;
      err.attr("field") = e.field();
      err.attr("problem") = e.problem();
      PyErr_SetObject(input_error->ptr(), err.ptr());
    }
  });

  py::class_<bfsim::Scenario>(mod, "Scenario", "A parsed, validated scenario (a value: copies are independent)")
      .def_readonly("name", &bfsim::Scenario::name)
      .def_readonly("source", &bfsim::Scenario::source)
      .def_readonly("description", &bfsim::Scenario::description)
      .def_readwrite("seed", &bfsim::Scenario::seed)
      .def_readonly("dimension", &bfsim::Scenario::dimension)
      .def_readonly("duration", &bfsim::Scenario::duration)
      .def_readonly("record_every", &bfsim::Scenario::record_every)
      .def_readonly("tolerance", &bfsim::Scenario::tolerance)
      .def_property_readonly("n", &bfsim::Scenario::n)
      .def_property_readonly("law", [](const bfsim::Scenario& s) { return s.controller.law; })
      .def_property_readonly("robots",
                             [](const bfsim::Scenario& s) {
                               std::vector<std::string> names;
                               for (const auto& r : s.robots) names.push_back(r.name);
                               return names;
                             })
      .def_property_readonly("controller",
                             [](const bfsim::Scenario& s) {
                               py::dict c;
                               c["law"] = s.controller.law;
                               c["a"] = s.controller.a;
                               c["b"] = s.controller.b;
                               c["h"] = s.controller.h;
                               c["T"] = s.controller.T;
                               c["tick"] = s.controller.tick;
                               return c;
                             })
      .def("to_yaml", &bfsim::scenario_yaml, "The scenario as a schema-v1 file (as a run folder's scenario.yaml)")
      .def("copy", [](const bfsim::Scenario& s) { return s; })
      .def("__copy__", [](const bfsim::Scenario& s) { return s; })
      .def("__repr__", [](const bfsim::Scenario& s) {
        return "<bfsim.Scenario '" + s.name + "': " + std::to_string(s.n()) + " robots, d = " +
               std::to_string(s.dimension) + ", law " + s.controller.law + ">";
      });

  mod.def(
      "load_scenario",
      [](const std::string& path, const std::vector<std::string>& sets) {
        return bfsim::load_scenario(path, to_overrides(sets));
      },
      py::arg("path"), py::arg("sets"));
  mod.def(
      "parse_scenario",
      [](const std::string& text, const std::string& source, const std::vector<std::string>& sets) {
        return bfsim::parse_scenario(text, source, to_overrides(sets));
      },
      py::arg("text"), py::arg("source"), py::arg("sets"));
  mod.def(
      "check_json",
      [](const bfsim::Scenario& sc) {
        bfsim::validate(sc);
        return bfsim::check_json(sc, bfsim::build_formation(sc), -1);
      },
      py::arg("scenario"));

  py::class_<PyModel>(mod, "Model", "The immutable half of a simulation: scenario, formation, sensors, law")
      .def(py::init([](const bfsim::Scenario& sc, const py::object& law, bool allow_nonunique,
                       std::optional<std::uint64_t> seed) { return make_py_model(sc, law, allow_nonunique, seed); }),
           py::arg("scenario"), py::arg("law") = py::none(), py::arg("allow_nonunique") = false,
           py::arg("seed") = py::none())
      .def_property_readonly("scenario", [](const PyModel& pm) { return pm.m->scenario; })
      .def_property_readonly("law", [](const PyModel& pm) { return pm.law; })
      .def_property_readonly("n", [](const PyModel& pm) { return pm.m->formation.n; })
      .def_property_readonly("d", [](const PyModel& pm) { return pm.m->formation.d; })
      .def_property_readonly("followers", [](const PyModel& pm) { return pm.m->formation.followers; })
      .def_property_readonly("leaders", [](const PyModel& pm) { return pm.m->formation.leaders; })
      .def_property_readonly("ticks", [](const PyModel& pm) { return pm.m->ticks; })
      .def_property_readonly("steps_per_tick", [](const PyModel& pm) { return pm.m->steps_per_tick; })
      .def_property_readonly("p_star", [](const PyModel& pm) { return vec3_array(pm.m->formation.p_star_W); })
      .def_property_readonly("design", [](const PyModel& pm) { return design_info(*pm.m); })
      .def("__repr__", [](const PyModel& pm) {
        return "<bfsim.Model '" + pm.m->scenario.name + "': " + std::to_string(pm.m->formation.n) + " robots, law " +
               (pm.law.is_none() ? pm.m->scenario.controller.law : std::string("(Python)")) + ">";
      });

  py::class_<PyState>(mod, "State", "The mutable half: time, positions, velocities, commands (a value)")
      .def(py::init([](const PyModel& pm) { return PyState(bfsim::State(*pm.m)); }), py::arg("model"))
      .def_property_readonly("t", [](const PyState& st) { return st.s.t; })
      .def_property_readonly("tick", [](const PyState& st) { return st.s.tick; })
      .def_property_readonly("steps", [](const PyState& st) { return st.s.step; })
      .def_property_readonly("error", [](const PyState& st) { return st.s.error; })
      .def_property_readonly("min_separation", [](const PyState& st) { return st.s.clearance.min_separation; })
      .def_property_readonly("min_clearance", [](const PyState& st) { return st.s.clearance.min_clearance; })
      .def_property_readonly("p", [](py::object self) { return view(self, self.cast<PyState&>().s.p_W); })
      .def_property_readonly("v", [](py::object self) { return view(self, self.cast<PyState&>().s.v_W); })
      .def_property_readonly("u", [](py::object self) { return view(self, self.cast<PyState&>().s.u); })
      .def_property_readonly("yaw", [](const PyState& st) {
        return py::array_t<double>(static_cast<py::ssize_t>(st.s.yaw.size()), st.s.yaw.data());
      }, "Each robot's heading [rad] about z (a copy; it changes for unicycle robots only)")
      .def("copy", &PyState::copy, "An independent snapshot (as C++'s State copy)")
      .def("__copy__", &PyState::copy)
      .def("__repr__", [](const PyState& st) {
        return "<bfsim.State t = " + std::to_string(st.s.t) + " s, " + std::to_string(st.s.p_W.size()) + " robots>";
      });

  mod.def(
      "step",
      [](const PyModel& pm, PyState& st, long n) {
        check_fits(pm, st);
        st.refuse_own_step("bfsim.step");
        if (n < 0) throw py::value_error("bfsim.step: n must be >= 0");
        std::optional<py::error_already_set> interrupted;
        {
          py::gil_scoped_release nogil;
          const Stepping lock(*st.lock);
          const KeepLawInterrupt not_a_run(nullptr);  // (a step inside a law inside a run)
          for (long k = 0; k < n; ++k) {
            bfsim::step(*pm.m, st.s);
            if ((k + 1) % 8192 == 0 && (interrupted = poll_signals())) break;  // whole steps only
          }
        }
        if (interrupted) throw *interrupted;
      },
      py::arg("model"), py::arg("state"), py::arg("n") = 1,
      "Advance `state` by n physics steps (control ticks when due); releases the GIL");

  mod.def("metric_columns", [] {
    py::list out;
    for (const bfsim::MetricColumn& c : bfsim::metric_columns()) {
      py::dict d;
      d["name"] = c.name;
      d["unit"] = c.unit;
      d["doc"] = c.doc;
      d["when"] = c.when;
      out.append(d);
    }
    return out;
  });

  mod.def(
      "run_model",
      [](const PyModel& pm, const std::string& out, bool force) {
        RunResult r = run_model(pm, out, force);
        const auto records = static_cast<py::ssize_t>(r.rec_t.size());
        py::dict metrics = metrics_dict(std::move(r.t), std::move(r.metrics), r.present);
        return py::make_tuple(r.summary_json, metrics, take_vector(std::move(r.rec_t), {records}),
                              take_vector(std::move(r.rec), {records, r.n, 9}));
      },
      py::arg("model"), py::arg("out"), py::arg("force"));

  mod.def(
      "load_run",
      [](const std::string& dir) {
        bfsim::RecordedRun rr = bfsim::load_run(dir);
        const auto records = static_cast<py::ssize_t>(rr.p_W.size());
        const py::ssize_t n = records ? static_cast<py::ssize_t>(rr.p_W[0].size()) : rr.scenario.n();
        py::array_t<double> p({records, n, py::ssize_t{3}});
        double* out = p.mutable_data();
        for (const auto& rec : rr.p_W) {
          for (const Vec3& v : rec) {
            for (int k = 0; k < 3; ++k) *out++ = v[k];
          }
        }
        std::vector<bool> present;  // the columns the folder's metrics.csv has (read_metrics: never empty)
        for (const auto& column : rr.metrics) present.push_back(!column.empty());
        py::dict metrics = metrics_dict(std::move(rr.metric_t), std::move(rr.metrics), present);
        const auto nt = static_cast<py::ssize_t>(rr.t.size());
        return py::make_tuple(std::move(rr.scenario), take_vector(std::move(rr.t), {nt}), p, metrics);
      },
      py::arg("dir"));
}
