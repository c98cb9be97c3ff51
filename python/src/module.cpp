// sslrl._core: the compiled part of the Python module (docs/python.md). The environments
// (Env, VecEnv), the experiments and worlds, the evaluation on the fixed test episodes and
// TD value iteration training; sslrl.sim is in sim_bindings.cpp. The pure-Python package
// (python/sslrl) wraps these classes with the spaces and the gymnasium-style API.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "app/scene.hpp"
#include "app/train_command.hpp"
#include "app/world.hpp"
#include "env.hpp"
#include "rl/learner.hpp"
#include "rl/model_file.hpp"
#include "tasks/evaluation.hpp"

namespace py = pybind11;

namespace sslrl::python {

void bind_sim(py::module_& m);

namespace {

using SpecPtr = std::shared_ptr<Spec>;

py::dtype obs_dtype(bool as_double) { return as_double ? py::dtype::of<double>() : py::dtype::of<float>(); }

// A discrete action: an integer (Python int, numpy integer, 0-d integer array), in range.
int discrete_action(const Spec& s, const py::handle& a) {
  if (PyBool_Check(a.ptr()) || !PyIndex_Check(a.ptr())) {
    throw py::type_error(fmt::format("a discrete action is an integer index 0..{}, got {}",
                                     s.task->num_actions() - 1, std::string(py::str(py::type::of(a)))));
  }
  const Py_ssize_t v = PyNumber_AsSsize_t(a.ptr(), nullptr);
  if (v == -1 && PyErr_Occurred()) throw py::error_already_set();
  if (v < 0 || v >= s.task->num_actions()) {
    throw py::value_error(fmt::format("action {} is out of range: {} has {} actions (0..{})", v,
                                      s.experiment.name, s.task->num_actions(), s.task->num_actions() - 1));
  }
  return static_cast<int>(v);
}

tasks::VelocityAction velocity_action(const py::handle& a) {
  auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!arr || arr.ndim() != 1 || arr.shape(0) != 3) {
    throw py::value_error("a velocity action is 3 numbers: vx, vy (m/s, robot frame) and omega (rad/s)");
  }
  const double* p = arr.data();
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(p[k])) {
      throw py::value_error(fmt::format("velocity action [{}, {}, {}]: every component must be finite", p[0], p[1], p[2]));
    }
  }
  return {p[0], p[1], p[2]};
}

py::dict step_info(const Spec& s, const Slot& slot, const StepResult& r) {
  py::dict info;
  info["outcome"] = r.outcome;
  info["outcome_name"] = std::string(s.task->outcome_name(r.outcome));
  info["control_steps"] = r.control_steps;
  info["episode_seed"] = slot.episode_seed();
  if (r.terminated || r.truncated) {
    const tasks::ShootEpisode& e = slot.episode();
    info["goal_time"] = e.goal_step() >= 0 ? e.goal_step() * e.world_model().timing.dt : -1.0;
    py::dict episode;
    episode["r"] = slot.episode_return();
    episode["l"] = slot.episode_length();
    info["episode"] = episode;
  }
  return info;
}

// One environment (sslrl.make).
class PyEnv {
 public:
  PyEnv(SpecPtr spec, bool obs_double) : spec_(std::move(spec)), double_(obs_double) {}

  py::tuple reset(std::optional<std::uint64_t> seed) {
    slot_.reset(*spec_->task, seed);
    py::dict info;
    info["episode_seed"] = slot_.episode_seed();
    return py::make_tuple(observe(), info);
  }

  py::tuple step(const py::handle& action) {
    if (!slot_.started()) throw std::logic_error("step() before reset(): call env.reset(seed=...) first");
    StepResult r;
    if (spec_->actions == ActionKind::discrete) {
      r = slot_.step(*spec_->task, discrete_action(*spec_, action));
    } else {
      r = slot_.step(*spec_->task, velocity_action(action));
    }
    return py::make_tuple(observe(), r.reward, r.terminated, r.truncated, step_info(*spec_, slot_, r));
  }

  const Spec& spec() const { return *spec_; }
  SpecPtr spec_ptr() const { return spec_; }
  bool obs_double() const { return double_; }
  const Slot& slot() const { return slot_; }

 private:
  py::array observe() const {
    py::array out(obs_dtype(double_), std::vector<py::ssize_t>{spec_->task->num_features()});
    if (double_) {
      slot_.observe(*spec_->task, static_cast<double*>(out.mutable_data()));
    } else {
      slot_.observe(*spec_->task, static_cast<float*>(out.mutable_data()));
    }
    return out;
  }
  SpecPtr spec_;
  bool double_;
  Slot slot_;
};

// The environments of sslrl.make_vec: arrays allocated once and written in place.
class PyVecEnv {
 public:
  PyVecEnv(SpecPtr spec, int num_envs, int threads, bool obs_double)
      : batch_(spec, num_envs, threads), spec_(std::move(spec)) {
    const py::ssize_t n = num_envs;
    const py::ssize_t f = spec_->task->num_features();
    obs_ = py::array(obs_dtype(obs_double), std::vector<py::ssize_t>{n, f});
    final_obs_ = py::array(obs_dtype(obs_double), std::vector<py::ssize_t>{n, f});
    reward_ = py::array_t<double>(n);
    terminated_ = py::array_t<bool>(n);
    truncated_ = py::array_t<bool>(n);
    outcome_ = py::array_t<std::int32_t>(n);
    done_ = py::array_t<bool>(n);
    std::memset(done_.mutable_data(), 0, static_cast<std::size_t>(n));
    b_.obs = obs_.mutable_data();
    b_.final_obs = final_obs_.mutable_data();
    b_.obs_double = obs_double;
    b_.reward = reward_.mutable_data();
    b_.terminated = terminated_.mutable_data();
    b_.truncated = truncated_.mutable_data();
    b_.outcome = outcome_.mutable_data();
    b_.done = done_.mutable_data();
  }

  py::tuple reset(const py::object& seed) {
    std::vector<std::uint64_t> seeds;
    const std::size_t n = static_cast<std::size_t>(batch_.size());
    if (!seed.is_none()) {
      if (PyIndex_Check(seed.ptr())) {
        // Environment i of seed s starts with the episode of seed s + i (as gymnasium's
        // vector environments seed theirs).
        const std::uint64_t s = seed.cast<std::uint64_t>();
        for (std::size_t i = 0; i < n; ++i) seeds.push_back(s + i);
      } else {
        seeds = seed.cast<std::vector<std::uint64_t>>();
        if (seeds.size() != n) {
          throw py::value_error(fmt::format("reset(seed=[...]) needs one seed per environment: {}, got {}", n, seeds.size()));
        }
      }
    }
    {
      py::gil_scoped_release release;
      batch_.reset(seeds, b_);
    }
    started_ = true;
    py::dict info;
    py::array_t<std::uint64_t> es(static_cast<py::ssize_t>(n));
    for (std::size_t i = 0; i < n; ++i) es.mutable_data()[i] = batch_.slot(static_cast<int>(i)).episode_seed();
    info["episode_seed"] = es;
    info["_episode_seed"] = all_true();
    return py::make_tuple(obs_, info);
  }

  py::tuple step(const py::handle& actions) {
    if (!started_) throw std::logic_error("step() before reset(): call envs.reset(seed=...) first");
    const int n = batch_.size();
    if (spec_->actions == ActionKind::discrete) {
      auto a = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(actions);
      const py::array raw = py::array::ensure(actions);
      if (!a || !raw || a.ndim() != 1 || a.shape(0) != n) {
        throw py::value_error(fmt::format("actions: one integer per environment, shape ({},)", n));
      }
      if (raw.dtype().kind() != 'i' && raw.dtype().kind() != 'u') {
        throw py::type_error(fmt::format("actions: integer indices expected, got dtype {}", std::string(py::str(raw.dtype()))));
      }
      const std::int64_t* p = a.data();
      const int na = spec_->task->num_actions();
      for (int i = 0; i < n; ++i) {
        if (p[i] < 0 || p[i] >= na) {
          throw py::value_error(fmt::format("actions[{}] = {} is out of range: {} has {} actions (0..{})", i, p[i],
                                            spec_->experiment.name, na, na - 1));
        }
      }
      const Busy busy(stepping_);
      py::gil_scoped_release release;
      batch_.step(p, b_);
    } else {
      auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(actions);
      if (!a || a.ndim() != 2 || a.shape(0) != n || a.shape(1) != 3) {
        throw py::value_error(fmt::format("actions: (vx, vy, omega) per environment, shape ({}, 3)", n));
      }
      const double* p = a.data();
      for (int i = 0; i < 3 * n; ++i) {
        if (!std::isfinite(p[i])) {
          throw py::value_error(fmt::format("actions[{}]: every component of a velocity action must be finite, got {}",
                                            i / 3, p[i]));
        }
      }
      const Busy busy(stepping_);
      py::gil_scoped_release release;
      batch_.step(p, b_);
    }
    return py::make_tuple(obs_, reward_, terminated_, truncated_, info());
  }

  int num_envs() const { return batch_.size(); }
  bool stepping() const { return stepping_; }
  int threads() const { return batch_.threads(); }
  std::int64_t control_steps() const { return batch_.control_steps(); }
  SpecPtr spec_ptr() const { return spec_; }
  const py::array& obs() const { return obs_; }

 private:
  py::array all_true() const {
    py::array_t<bool> m(batch_.size());
    std::memset(m.mutable_data(), 1, static_cast<std::size_t>(batch_.size()));
    return m;
  }

  // gymnasium 0.29's vector info: every key with a boolean mask "_key" of the environments
  // it holds a value for. An environment whose episode ended in this step has been reset: its
  // final observation and the final step's info are in final_observation / final_info.
  py::dict info() const {
    py::dict d;
    d["outcome"] = outcome_;
    d["_outcome"] = all_true();
    const bool* done = done_.data();
    const int n = batch_.size();
    bool any = false;
    for (int i = 0; i < n; ++i) any = any || done[i];
    if (!any) return d;
    py::array final_obs(py::dtype("O"), std::vector<py::ssize_t>{n});
    py::array final_info(py::dtype("O"), std::vector<py::ssize_t>{n});
    py::array_t<bool> mask(n);
    auto* fo = static_cast<PyObject**>(final_obs.mutable_data());
    auto* fi = static_cast<PyObject**>(final_info.mutable_data());
    const py::ssize_t f = spec_->task->num_features();
    for (int i = 0; i < n; ++i) {
      mask.mutable_data()[i] = done[i];
      py::object o = py::none();
      py::object inf = py::none();
      if (done[i]) {
        py::array row(final_obs_.dtype(), std::vector<py::ssize_t>{f});
        std::memcpy(row.mutable_data(), static_cast<const char*>(final_obs_.data()) + i * f * final_obs_.itemsize(),
                    static_cast<std::size_t>(f * final_obs_.itemsize()));
        o = row;
        py::dict fd;
        fd["outcome"] = outcome_.data()[i];
        fd["outcome_name"] = std::string(spec_->task->outcome_name(outcome_.data()[i]));
        const Batch::Final& fin = batch_.final(i);
        fd["goal_time"] = fin.goal_time;
        fd["episode_seed"] = fin.seed;
        py::dict episode;
        episode["r"] = fin.episode_return;
        episode["l"] = fin.length;
        fd["episode"] = episode;
        inf = fd;
      }
      // The object arrays start out holding None references; replace them.
      Py_XDECREF(fo[i]);
      fo[i] = o.release().ptr();
      Py_XDECREF(fi[i]);
      fi[i] = inf.release().ptr();
    }
    d["final_observation"] = final_obs;
    d["_final_observation"] = mask;
    d["final_info"] = final_info;
    d["_final_info"] = mask;
    return d;
  }

  Batch batch_;
  SpecPtr spec_;
  Batch::Buffers b_;
  py::array obs_, final_obs_;
  py::array_t<double> reward_;
  py::array_t<bool> terminated_, truncated_, done_;
  py::array_t<std::int32_t> outcome_;
  bool started_ = false;
  // True while step() runs its environments (without the GIL): another Python thread that
  // reads it as true ran during a step (the GIL test).
  std::atomic<bool> stepping_{false};
  struct Busy {
    explicit Busy(std::atomic<bool>& f) : flag(f) { flag = true; }
    ~Busy() { flag = false; }
    Busy(const Busy&) = delete;
    Busy& operator=(const Busy&) = delete;
    std::atomic<bool>& flag;
  };
};

// The final evaluation of a policy on the experiment's test episodes (tasks/evaluation.hpp),
// as Python sees it.
struct Summary {
  tasks::EvaluationSummary s;
  bool pass = false;
  std::string policy;
  py::dict failures() const {
    py::dict d;
    for (int o = tasks::kGoal + 1; o < tasks::kNumOutcomes; ++o) d[py::str(std::string(tasks::outcome_name(o)))] = s.count(o);
    d["truncated"] = s.count(rl::kOutcomeTruncated);
    return d;
  }
};

int resolve_threads(int threads) {
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

Summary evaluate_builtin(const Spec& spec, const std::string& policy, int episodes, int threads) {
  const app::ExperimentConfig& x = spec.experiment;
  const tasks::ShootTask& task = *spec.task;
  const int n = episodes > 0 ? episodes : x.test_episodes;
  const int t = resolve_threads(threads);
  Summary r;
  r.pass = task.is_pass();
  py::gil_scoped_release release;
  if (policy == "handcoded") {
    r.s = app::evaluate_handcoded(x, task, n, t);
  } else if (policy == "handcoded-simple") {
    r.s = app::evaluate_handcoded_simple(x, task, n, t);
  } else if (policy == "random") {
    r.s = app::evaluate_random(x, task, n, t);
  } else {
    rl::LoadedModel m;
    try {
      m = app::load_skill_model(policy, x);
    } catch (const rl::ModelFileError& e) {
      throw std::invalid_argument(e.what());
    }
    r.s = app::evaluate_learned(x, task, m.mlp, n, t);
    r.policy = "learned";
    return r;
  }
  r.policy = policy;
  return r;
}

}  // namespace
}  // namespace sslrl::python

using namespace sslrl;          // NOLINT: the module's definitions below
using namespace sslrl::python;  // NOLINT

PYBIND11_MODULE(_core, m) {
  m.doc() = "sslrl's compiled core: environments, evaluation and the simulator (docs/python.md)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const app::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const rl::ModelFileError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<Spec, SpecPtr>(m, "Spec", "An experiment (in a world) as an environment")
      .def_property_readonly("name", [](const Spec& s) { return s.experiment.name; })
      .def_property_readonly("stem", [](const Spec& s) { return s.stem; })
      .def_property_readonly("id", [](const Spec& s) { return s.experiment.name; }, "the name (gymnasium's EnvSpec.id)")
      .def_property_readonly("max_episode_steps", [](const Spec& s) { return s.task->max_world_steps(); },
                             "the most decisions an episode can take (gymnasium's EnvSpec.max_episode_steps)")
      .def_property_readonly("variant", [](const Spec& s) { return s.experiment.variant; })
      .def_property_readonly("title", [](const Spec& s) { return s.experiment.title; })
      .def_property_readonly("world", [](const Spec& s) { return s.experiment.world; })
      .def_property_readonly("actions", [](const Spec& s) { return s.actions == ActionKind::discrete ? "discrete" : "velocity"; })
      .def_property_readonly("mode", [](const Spec& s) { return s.train ? "train" : "play"; })
      .def_property_readonly("num_features", [](const Spec& s) { return s.task->num_features(); })
      .def_property_readonly("num_actions", [](const Spec& s) { return s.task->num_actions(); })
      .def_property_readonly("feature_names", [](const Spec& s) { return s.task->feature_names(); })
      .def_property_readonly("action_table", [](const Spec& s) {
        py::array_t<double> t({static_cast<py::ssize_t>(s.task->num_actions()), py::ssize_t{3}});
        auto w = t.mutable_unchecked<2>();
        for (int a = 0; a < s.task->num_actions(); ++a) {
          const tasks::Action& act = s.task->actions()[static_cast<std::size_t>(a)];
          w(a, 0) = act.direction;
          w(a, 1) = act.speed;
          w(a, 2) = act.omega;
        }
        return t;
      }, "one row per discrete action: direction (rad, robot frame), speed (m/s), omega (rad/s)")
      .def_property_readonly("max_speed", [](const Spec& s) { return s.task->agent_model().robot.max_speed; })
      .def_property_readonly("max_angular_speed", [](const Spec& s) { return s.task->agent_model().robot.max_angular_speed; })
      .def_property_readonly("max_decisions", [](const Spec& s) { return s.task->max_world_steps(); })
      .def_property_readonly("control_steps_per_decision", [](const Spec& s) { return s.task->replan_steps(); })
      .def_property_readonly("dt", [](const Spec& s) { return s.task->model().timing.dt; })
      .def_property_readonly("is_pass", [](const Spec& s) { return s.task->is_pass(); })
      .def_property_readonly("d_max", [](const Spec& s) { return s.task->config().d_max; },
                             "m, D_max: the ball is lost beyond this distance (features 0, 8-11 are scaled by it)")
      .def_property_readonly("staging_offset", [](const Spec& s) {
        const tasks::ShootTaskConfig& c = s.task->config();
        return s.task->agent_model().robot.front_distance + s.task->agent_model().ball.radius + c.staging_distance;
      }, "m, the shaping's staging point: this far behind the ball's centre on the ball-target line")
      .def_property_readonly("shaping_weight", [](const Spec& s) { return s.task->config().shaping_weight; })
      .def_property_readonly("gamma", [](const Spec& s) { return s.experiment.learner.gamma; })
      .def_property_readonly("test_seed", [](const Spec& s) { return s.experiment.learner.test_seed; })
      .def_property_readonly("test_episodes", [](const Spec& s) { return s.experiment.test_episodes; })
      .def_property_readonly("config_toml", [](const Spec& s) { return s.experiment.text; })
      .def("test_seeds", [](const Spec& s, int count) {
        return rl::test_episode_seeds(s.experiment.learner.test_seed, count > 0 ? count : s.experiment.test_episodes);
      }, py::arg("count") = 0, "the seeds of the fixed test episodes, as `sslrl eval` plays them")
      .def("outcome_name", [](const Spec& s, int o) { return std::string(s.task->outcome_name(o)); });

  m.def("make_spec", &make_spec, py::arg("name"), py::arg("variant") = "", py::arg("world") = "realistic",
        py::arg("actions") = "discrete", py::arg("mode") = "play");
  m.def("shipped_experiments", [] {
    std::vector<std::tuple<std::string, std::vector<std::string>>> out;
    for (const app::ShippedExperiment& e : app::shipped_experiments()) {
      out.emplace_back(std::string(e.stem), app::experiment_variants(e.text, e.stem));
    }
    return out;
  });
  m.def("shipped_worlds", [] {
    std::vector<std::string> out;
    for (const app::ShippedWorld& w : app::shipped_worlds()) out.emplace_back(w.name);
    return out;
  });
  m.def("episode_seed", &episode_seed, py::arg("base"), py::arg("k"),
        "the seed of an environment's k-th episode after reset(seed=base)");
  m.def("outcome_names", [] {
    std::vector<std::string> out;
    for (int o = 0; o < tasks::kNumOutcomes; ++o) out.emplace_back(tasks::outcome_name(o));
    return out;
  });

  py::class_<PyEnv>(m, "Env", py::dynamic_attr())
      .def(py::init<SpecPtr, bool>(), py::arg("spec"), py::arg("obs_double") = false)
      .def("_reset", &PyEnv::reset, py::arg("seed") = py::none())
      .def("step", &PyEnv::step, py::arg("action"),
           "one decision: returns (obs, reward, terminated, truncated, info)")
      .def_property_readonly("spec_core", &PyEnv::spec_ptr)
      .def_property_readonly("episode_seed", [](const PyEnv& e) {
        if (!e.slot().started()) throw std::logic_error("no episode yet: call reset() first");
        return e.slot().episode_seed();
      });

  py::class_<PyVecEnv>(m, "VecEnv", py::dynamic_attr())
      .def(py::init<SpecPtr, int, int, bool>(), py::arg("spec"), py::arg("num_envs"), py::arg("threads") = 0,
           py::arg("obs_double") = false)
      .def("_reset", &PyVecEnv::reset, py::arg("seed") = py::none())
      .def("step", &PyVecEnv::step, py::arg("actions"),
           "one decision of every environment, on C++ threads without the GIL: returns "
           "(obs, rewards, terminated, truncated, info); the arrays are the same objects every step")
      .def_property_readonly("num_envs", &PyVecEnv::num_envs)
      .def_property_readonly("num_threads", &PyVecEnv::threads)
      .def_property_readonly("_stepping", &PyVecEnv::stepping, "true while a step() runs its environments")
      .def_property_readonly("control_steps", &PyVecEnv::control_steps,
                             "control steps the world took in all environments so far")
      .def_property_readonly("spec_core", &PyVecEnv::spec_ptr);

  py::class_<Summary>(m, "Summary", "An evaluation on test episodes (tasks/evaluation.hpp)")
      .def_property_readonly("episodes", [](const Summary& s) { return s.s.episodes; })
      .def_property_readonly("successes", [](const Summary& s) { return s.s.successes; })
      .def_property_readonly("success_rate", [](const Summary& s) { return s.s.success_rate(); })
      .def_property_readonly("ci95", [](const Summary& s) { return py::make_tuple(s.s.ci95().lo, s.s.ci95().hi); })
      .def_property_readonly("mean_time_to_goal", [](const Summary& s) { return s.s.mean_time_to_goal; })
      .def_property_readonly("failures", &Summary::failures)
      .def_readwrite("policy", &Summary::policy)
      .def("line", [](const Summary& s, const std::string& label) { return app::summary_line(label, s.s, s.pass); },
           py::arg("label"), "the line `sslrl eval` prints")
      .def("__repr__", [](const Summary& s) { return "<sslrl.Summary " + app::summary_line(s.policy, s.s, s.pass) + ">"; });

  m.def("evaluate_builtin", &evaluate_builtin, py::arg("spec"), py::arg("policy"), py::arg("episodes") = 0,
        py::arg("threads") = 0,
        "`sslrl eval` on the test episodes: policy 'handcoded', 'handcoded-simple', 'random' or a model file");
  m.def("summarize", [](const Spec& spec, const std::vector<int>& outcomes, const std::vector<double>& goal_times,
                        const std::string& policy) {
    if (outcomes.size() != goal_times.size()) throw py::value_error("summarize: one goal time per outcome");
    std::vector<tasks::EpisodeResult> results(outcomes.size());
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
      results[i].outcome = outcomes[i];
      results[i].time_to_goal = goal_times[i];
    }
    Summary r;
    r.s = tasks::summarize(results);
    r.pass = spec.task->is_pass();
    r.policy = policy;
    return r;
  }, py::arg("spec"), py::arg("outcomes"), py::arg("goal_times"), py::arg("policy") = "policy");

  m.def("train_td", [](const Spec& spec, const std::string& out, std::optional<std::int64_t> episodes,
                       std::optional<std::uint64_t> seed, int threads, bool baseline) {
    app::TrainOptions o;
    o.out = out;
    o.episodes = episodes;
    o.seed = seed;
    o.threads = threads;
    o.quiet = true;
    o.baseline = baseline;
    o.world = spec.experiment.world;
    o.eval_worlds = {spec.experiment.world};
    std::ostringstream text;
    {
      py::gil_scoped_release release;
      app::train_and_evaluate(spec.experiment, o, text);
    }
    return text.str();
  }, py::arg("spec"), py::arg("out"), py::arg("episodes") = py::none(), py::arg("seed") = py::none(),
     py::arg("threads") = 0, py::arg("baseline") = false,
     "`sslrl train` (TD value iteration) into the run directory `out`; returns what it printed");

  m.def("run_random_decisions", [](const Spec& spec, int num_envs, int decisions, int threads, std::uint64_t seed) {
    py::gil_scoped_release release;
    return run_random_decisions(spec, num_envs, decisions, threads, seed);
  }, py::arg("spec"), py::arg("num_envs"), py::arg("decisions"), py::arg("threads") = 1, py::arg("seed") = 1,
     "the random-action loop of a VecEnv in C++ alone; returns the control steps taken (benchmarks)");

  py::module_ sim = m.def_submodule("sim", "the simulator: Model, State, step and events (sim/)");
  bind_sim(sim);
}
