#include "python/python_law.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "engine/study/section_readers.h"

namespace py = pybind11;

namespace perch {
namespace {

// The plan as a law sees it, valid during the call it is handed to (the study's plan outlives it).
struct PlanView {
  const Plan* plan = nullptr;
};

py::array_t<double> Copy(std::span<const double> values) {
  py::array_t<double> array(static_cast<py::ssize_t>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) array.mutable_at(static_cast<py::ssize_t>(i)) = values[i];
  array.attr("setflags")(py::arg("write") = false);
  return array;
}

py::array_t<double> StateArray(const State& state) { return Copy({state.data(), state.size()}); }

py::array_t<double> MemoryArray(const ControllerMemory& memory) {
  std::vector<double> both(memory.continuous.begin(), memory.continuous.end());
  both.insert(both.end(), memory.discrete.begin(), memory.discrete.end());
  return Copy(both);
}

// The 12 numbers of a ReferencePoint in perch.REFERENCE_NAMES' order, as a compiled law reads them.
std::array<double, 12> ReferenceRow(const ReferencePoint& r) {
  return {r.time_s,    r.x_m,           r.z_m,           r.u_mps,
          r.w_mps,     r.ax_mps2,       r.az_mps2,       r.pitch_rad,
          r.pitch_rate_radps, r.pitch_accel_radps2, r.pitch_jerk_radps3, r.thrust_N};
}

}  // namespace

std::string ForeignLaw::error() const {
  std::lock_guard lock(error_mutex_);
  return error_;
}

void ForeignLaw::Fail(const std::string& message) const {
  std::lock_guard lock(error_mutex_);
  if (error_.empty()) error_ = "controller " + name_ + " (" + kind_ + "): " + message;
}

PythonLaw::PythonLaw(py::object law, std::string name) : ForeignLaw(std::move(name), "Python"), law_(std::move(law)) {
  const py::object names = py::getattr(law_, "state_names", py::tuple());
  std::vector<std::string> state_names;
  try {
    state_names = names.cast<std::vector<std::string>>();
  } catch (const py::cast_error&) {
    throw std::invalid_argument("controller " + name_ + " (Python): state_names must be a sequence of str");
  }
  const bool continuous = py::hasattr(law_, "derivative") && !py::getattr(law_, "derivative").is_none();
  const bool discrete = py::hasattr(law_, "update") && !py::getattr(law_, "update").is_none();
  if (!state_names.empty() && continuous == discrete) {
    throw std::invalid_argument("controller " + name_ + " (Python): a law with state_names defines exactly one of "
                                "derivative (continuous states) and update (at the flight computer's ticks)");
  }
  if (state_names.empty() && (continuous || discrete)) {
    throw std::invalid_argument("controller " + name_ + " (Python): defines " +
                                (continuous ? "derivative" : "update") + " but no state_names");
  }
  (continuous ? states_.continuous : states_.discrete) = std::move(state_names);
}

PythonLaw::~PythonLaw() {
  py::gil_scoped_acquire gil;  // the last reference may go on a worker thread
  law_ = py::object();
}

py::object PythonLaw::Call(const char* method, py::tuple arguments) const {
  for (int attempt = 0; attempt < 2; ++attempt) {
    try {
      return law_.attr(method)(*arguments);
    } catch (py::error_already_set& e) {
      // Ctrl-C met inside the law (its handler ran on this thread): the run stops after its block,
      // and this call is made again, so that the run's record is the law's, not a NaN's.
      if (e.matches(PyExc_KeyboardInterrupt) && attempt == 0) {
        interrupted_ = true;
        if (stop_ != nullptr) *stop_ = true;
        continue;
      }
      Fail(std::string(method) + " raised " + e.what());
    } catch (const std::exception& e) {
      Fail(std::string(method) + ": " + e.what());
    }
    break;
  }
  return py::object();
}

bool PythonLaw::Numbers(const char* method, const py::object& values, std::span<double> out) const {
  for (double& v : out) v = std::nan("");
  if (!values) return false;  // Call recorded why
  std::vector<double> numbers;
  try {
    numbers = values.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
    Fail(std::string(method) + " returned " + py::str(py::type::of(values)).cast<std::string>() +
         ". Expected a sequence of " + std::to_string(out.size()) + " numbers");
    return false;
  }
  if (numbers.size() != out.size()) {
    Fail(std::string(method) + " returned " + std::to_string(numbers.size()) + " values. Expected " +
         std::to_string(out.size()));
    return false;
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!std::isfinite(numbers[i])) {
      Fail(std::string(method) + " returned a non-finite value at index " + std::to_string(i));
      return false;
    }
    out[i] = numbers[i];
  }
  return true;
}

ControlOutput PythonLaw::ComputeWithMemory(double t_s, const State& state, const Plan& plan,
                                           const ControllerMemory& memory) const {
  ControlOutput out;
  out.reference = plan.AtTime(t_s);  // what the records show as the reference; the law may index otherwise
  out.pitch_command_rad = out.reference.pitch_rad;
  double command[2];
  {
    py::gil_scoped_acquire gil;
    const py::object result =
        states_.empty() ? Call("compute", py::make_tuple(t_s, StateArray(state), PlanView{&plan}))
                        : Call("compute", py::make_tuple(t_s, StateArray(state), PlanView{&plan}, MemoryArray(memory)));
    Numbers("compute", result, command);
  }
  out.command.thrust_N = command[0];
  out.command.moment_Nm = command[1];
  return out;
}

void PythonLaw::InitialMemory(const State& measured, const Plan& plan, std::span<double> continuous,
                              std::span<double> discrete) const {
  if (states_.empty()) return;
  std::span<double> memory = continuous.empty() ? discrete : continuous;
  py::gil_scoped_acquire gil;
  if (!py::hasattr(law_, "initial_state")) {
    for (double& v : memory) v = 0.0;
    return;
  }
  Numbers("initial_state", Call("initial_state", py::make_tuple(StateArray(measured), PlanView{&plan})), memory);
}

void PythonLaw::MemoryDerivative(double t_s, const State& measured, const Plan& plan, const ControllerMemory& memory,
                                 std::span<double> derivative) const {
  py::gil_scoped_acquire gil;
  Numbers("derivative",
          Call("derivative", py::make_tuple(t_s, StateArray(measured), PlanView{&plan}, MemoryArray(memory))), derivative);
}

void PythonLaw::AdvanceDiscrete(double t_s, const State& measured, const Plan& plan, const ControllerMemory& memory,
                                std::span<double> next) const {
  py::gil_scoped_acquire gil;
  Numbers("update", Call("update", py::make_tuple(t_s, StateArray(measured), PlanView{&plan}, MemoryArray(memory))),
          next);
}

CompiledLaw::CompiledLaw(Functions functions, std::vector<std::string> state_names, std::string name)
    : ForeignLaw(std::move(name), "compiled"), functions_(functions) {
  (functions_.derivative != nullptr ? states_.continuous : states_.discrete) = std::move(state_names);
}

void CompiledLaw::Call(const char* method, CompiledFunction function, double t_s, const State& state,
                       const Plan& plan, const ReferencePoint& by_time, const ControllerMemory& memory,
                       std::span<double> out) const {
  const std::array<double, 12> time_row = ReferenceRow(by_time);
  const std::array<double, 12> position_row = ReferenceRow(plan.AtPosition(state[kX]));
  const std::span<const double> kept = memory.continuous.empty() ? memory.discrete : memory.continuous;
  const double none = 0.0;
  function(t_s, state.data(), time_row.data(), position_row.data(), kept.empty() ? &none : kept.data(), out.data());
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (std::isfinite(out[i])) continue;
    Fail(std::string(method) + " wrote a non-finite value at index " + std::to_string(i));
    for (double& v : out) v = std::nan("");
    return;
  }
}

ControlOutput CompiledLaw::ComputeWithMemory(double t_s, const State& state, const Plan& plan,
                                             const ControllerMemory& memory) const {
  ControlOutput out;
  out.reference = plan.AtTime(t_s);
  out.pitch_command_rad = out.reference.pitch_rad;
  double command[2];
  Call("compute", functions_.compute, t_s, state, plan, out.reference, memory, command);
  out.command.thrust_N = command[0];
  out.command.moment_Nm = command[1];
  return out;
}

void CompiledLaw::InitialMemory(const State& measured, const Plan& plan, std::span<double> continuous,
                                std::span<double> discrete) const {
  std::span<double> memory = continuous.empty() ? discrete : continuous;
  for (double& v : memory) v = 0.0;
  if (functions_.initial_state == nullptr || memory.empty()) return;
  const std::vector<double> zeros(memory.size(), 0.0);
  Call("initial_state", functions_.initial_state, 0.0, measured, plan, plan.AtTime(0.0),
       continuous.empty() ? ControllerMemory{{}, zeros} : ControllerMemory{zeros, {}}, memory);
}

void CompiledLaw::MemoryDerivative(double t_s, const State& measured, const Plan& plan, const ControllerMemory& memory,
                                   std::span<double> derivative) const {
  Call("derivative", functions_.derivative, t_s, measured, plan, plan.AtTime(t_s), memory, derivative);
}

void CompiledLaw::AdvanceDiscrete(double t_s, const State& measured, const Plan& plan, const ControllerMemory& memory,
                                  std::span<double> next) const {
  Call("update", functions_.update, t_s, measured, plan, plan.AtTime(t_s), memory, next);
}

namespace {

// A perch.CompiledController's addresses (0: the method is absent) as the law.
std::shared_ptr<CompiledLaw> MakeCompiledLaw(const py::object& law, const std::string& name) {
  const auto addresses = law.attr("_addresses").cast<std::vector<std::uintptr_t>>();  // compute, derivative, update, initial
  CompiledLaw::Functions f;
  f.compute = reinterpret_cast<CompiledFunction>(addresses.at(0));
  f.derivative = reinterpret_cast<CompiledFunction>(addresses.at(1));
  f.update = reinterpret_cast<CompiledFunction>(addresses.at(2));
  f.initial_state = reinterpret_cast<CompiledFunction>(addresses.at(3));
  return std::make_shared<CompiledLaw>(f, law.attr("state_names").cast<std::vector<std::string>>(), name);
}

}  // namespace

Study StudyWithPythonLaws(const Study& study, const py::list& laws, MadeLaws* made) {
  Study with = study;
  for (const py::handle& item : laws) {
    const auto pair = item.cast<py::tuple>();
    const std::string name = pair[0].cast<std::string>();
    if (with.FindController(name) >= 0) {
      throw std::invalid_argument("controllers: " + name + " is already a controller of the study " + study.name +
                                  " (a Python law needs a name of its own)");
    }
    const auto object = py::reinterpret_borrow<py::object>(pair[1]);
    std::shared_ptr<const ForeignLaw> law;
    if (py::hasattr(object, "_addresses")) {
      law = MakeCompiledLaw(object, name);
    } else {
      auto python = std::make_shared<PythonLaw>(object, name);
      made->python.push_back(python.get());
      law = std::move(python);
    }
    made->all.push_back(law.get());
    if (!law->States().discrete.empty() && !study.flight_computer.IsDiscrete()) {
      throw std::invalid_argument("controller " + name + " (Python): update() advances at the flight computer's "
                                  "ticks, and the study's flight computer is continuous (flight_computer.rate_hz = 0)");
    }
    ControllerSpec spec;
    spec.name = name;
    spec.type = "python";
    spec.controller = std::move(law);
    spec.flight_computer = study.flight_computer;
    SetInitialRotors(with, &spec);
    with.controllers.push_back(std::move(spec));
  }
  return with;
}

std::string FirstLawError(const MadeLaws& laws) {
  for (const ForeignLaw* law : laws.all) {
    if (std::string error = law->error(); !error.empty()) return error;
  }
  return "";
}

bool AnyLawInterrupted(const MadeLaws& laws) {
  for (const PythonLaw* law : laws.python) {
    if (law->interrupted()) return true;
  }
  return false;
}

void BindPlanView(py::module_& m) {
  py::class_<ReferencePoint>(m, "ReferencePoint", "The plan's reference at one time (controllers/controller.h's ReferencePoint)")
      .def_readonly("time_s", &ReferencePoint::time_s)
      .def_readonly("x_m", &ReferencePoint::x_m)
      .def_readonly("z_m", &ReferencePoint::z_m)
      .def_readonly("u_mps", &ReferencePoint::u_mps)
      .def_readonly("w_mps", &ReferencePoint::w_mps)
      .def_readonly("ax_mps2", &ReferencePoint::ax_mps2)
      .def_readonly("az_mps2", &ReferencePoint::az_mps2)
      .def_readonly("pitch_rad", &ReferencePoint::pitch_rad)
      .def_readonly("pitch_rate_radps", &ReferencePoint::pitch_rate_radps)
      .def_readonly("pitch_accel_radps2", &ReferencePoint::pitch_accel_radps2)
      .def_readonly("pitch_jerk_radps3", &ReferencePoint::pitch_jerk_radps3)
      .def_readonly("thrust_N", &ReferencePoint::thrust_N);
  py::class_<PlanView>(m, "Plan", "The study's nominal plan, handed to a Python law's calls (valid during the call)")
      .def("at_time", [](const PlanView& p, double t_s) { return p.plan->AtTime(t_s); }, py::arg("t_s"))
      .def("at_position", [](const PlanView& p, double x_m) { return p.plan->AtPosition(x_m); }, py::arg("x_m"))
      .def("time_at_position", [](const PlanView& p, double x_m) { return p.plan->TimeAtPosition(x_m); },
           py::arg("x_m"));
}

}  // namespace perch
