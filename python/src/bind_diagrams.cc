// The framework in Python: System, its ports, Context, Diagram, DiagramBuilder and
// Simulator (docs/writing-a-block.md, "Wiring a diagram").
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>

#include "bindings.h"
#include "diagram_builder_handle.h"
#include "numpy_conversions.h"
#include "safedock/diagrams/simulator.h"
#include "safedock/diagrams/simulator_status.h"

namespace py = pybind11;

namespace safedock::python {
namespace {

constexpr auto kInternal = py::return_value_policy::reference_internal;

void BindPorts(py::module_& m) {
  py::class_<InputPort, std::unique_ptr<InputPort, py::nodelete>>(m, "InputPort", "A vector input of a System.")
      .def_property_readonly("name", &InputPort::get_name, "The port's name.")
      .def_property_readonly("index", &InputPort::get_index, "Its index among the system's inputs.")
      .def_property_readonly("size", &InputPort::size, "Number of elements.")
      .def(
          "Eval", [](const InputPort& p, const Context& c) { return ToArray(p.Eval(c)); }, py::arg("context"),
          "The input's value in `context` (the system's own context).")
      .def(
          "FixValue",
          [](const InputPort& p, Context* c, py::handle value) {
            p.FixValue(c, ToFiniteVector(value, p.size(), "the value of input '" + p.get_name() + "'"));
          },
          py::arg("context"), py::arg("value"), "Fixes the input's value in `context` (e.g. a diagram's exported input).")
      .def("__repr__", &InputPort::GetDescription);
  py::class_<OutputPort, std::unique_ptr<OutputPort, py::nodelete>>(m, "OutputPort", "A vector output of a System.")
      .def_property_readonly("name", &OutputPort::get_name, "The port's name.")
      .def_property_readonly("index", &OutputPort::get_index, "Its index among the system's outputs.")
      .def_property_readonly("size", &OutputPort::size, "Number of elements.")
      .def(
          "Eval", [](const OutputPort& p, const Context& c) { return ToArray(p.Eval(c)); }, py::arg("context"),
          "The output's value in `context` (the system's own context), a new array.")
      .def("__repr__", &OutputPort::GetDescription);
}

void BindContext(py::module_& m) {
  py::class_<Context>(m, "Context", "Time, state and parameters of a System (systems/framework/context.h).")
      .def_property_readonly("time", &Context::get_time, "Time [s].")
      .def("SetTime", &Context::SetTime, py::arg("t"), "Sets the time [s].")
      .def_property_readonly("num_continuous_states", &Context::num_continuous_states, "Size of the continuous state.")
      .def(
          "get_continuous_state_vector", [](const Context& c) { return ToArray(c.get_continuous_state_vector()); },
          "A copy of the continuous state (all leaves, in order).")
      .def(
          "SetContinuousState",
          [](Context& c, py::handle x) { c.SetContinuousState(ToFiniteVector(x, c.num_continuous_states(), "x")); },
          py::arg("x"), "Sets the continuous state (all leaves, in order; finite).")
      .def(
          "get_discrete_state_vector", [](const Context& c) { return ToArray(c.get_discrete_state_vector()); },
          "A copy of the discrete state.");
}

void BindSystem(py::module_& m) {
  py::class_<System, std::shared_ptr<System>>(m, "System", "A block or a diagram (systems/framework/system.h).")
      .def_property_readonly("name", &System::get_name, "The system's name.")
      .def("GetSystemPathname", &System::GetSystemPathname, "The path of names from the root diagram, e.g. 'loop/kp'.")
      .def_property_readonly("num_input_ports", &System::num_input_ports, "Number of inputs.")
      .def_property_readonly("num_output_ports", &System::num_output_ports, "Number of outputs.")
      .def("get_input_port", &System::get_input_port, py::arg("index"), kInternal, "Input `index`.")
      .def("get_output_port", &System::get_output_port, py::arg("index"), kInternal, "Output `index`.")
      .def(
          "GetInputPort", [](const System& s, const std::string& name) -> const InputPort& { return s.GetInputPort(name); },
          py::arg("name"), kInternal, "The input called `name` (ValueError listing the names otherwise).")
      .def(
          "GetOutputPort",
          [](const System& s, const std::string& name) -> const OutputPort& { return s.GetOutputPort(name); },
          py::arg("name"), kInternal, "The output called `name` (ValueError listing the names otherwise).")
      .def_property_readonly("num_continuous_states", &System::num_continuous_states, "Size of the continuous state.")
      .def_property_readonly("num_discrete_states", &System::num_discrete_states, "Size of the discrete state.")
      .def("CreateDefaultContext", &System::CreateDefaultContext, py::keep_alive<0, 1>(),
           "A new context with the defaults (it keeps the system alive).")
      .def("GetGraphvizString", &System::GetGraphvizString, "The system as GraphViz text.")
      .def("__repr__", [](const System& s) { return "<safedock.System '" + s.GetSystemPathname() + "'>"; });
  py::class_<Diagram, System, std::shared_ptr<Diagram>>(m, "Diagram", "Systems wired together; itself a System.")
      .def_property_readonly("num_subsystems", &Diagram::num_subsystems, "Number of direct subsystems.")
      .def("GetSubsystemByName", &Diagram::GetSubsystemByName, py::arg("name"), kInternal, "The subsystem called `name`.")
      .def("GetSubsystemContext", &Diagram::GetSubsystemContext, py::arg("subsystem"), py::arg("context"),
           py::return_value_policy::reference, py::keep_alive<0, 3>(), "The subsystem's part of the diagram's context.")
      .def(
          "GetMutableSubsystemContext",
          [](const Diagram& d, const System& s, Context& c) -> Context& { return d.GetMutableSubsystemContext(s, &c); },
          py::arg("subsystem"), py::arg("context"), py::return_value_policy::reference, py::keep_alive<0, 3>(),
          "The subsystem's part of the diagram's context, writable (e.g. to set a plant's initial state).");
}

void BindBuilder(py::module_& m) {
  py::class_<DiagramBuilderHandle>(m, "DiagramBuilder",
                                   "Adds blocks, connects ports and builds a Diagram (diagrams/diagram_builder.h). "
                                   "Add a block with AddSystem(cls, *args), e.g. AddSystem(safedock.Gain, -2.0, 1, 'kp').")
      .def(py::init([](const std::string& name) {
             return DiagramBuilderHandle{std::make_unique<DiagramBuilder>(name), nullptr};
           }),
           py::arg("name") = "diagram")
      .def(
          "Connect",
          [](DiagramBuilderHandle& b, const OutputPort& source, const InputPort& destination) {
            b.get().Connect(source, destination);
          },
          py::arg("source"), py::arg("destination"), "Connects an output to an input (sizes must match).")
      .def(
          "Connect",
          [](DiagramBuilderHandle& b, const System& source, const System& destination) { b.get().Connect(source, destination); },
          py::arg("source"), py::arg("destination"), "Connects the only output of `source` to the only input of `destination`.")
      .def(
          "ExportInput", [](DiagramBuilderHandle& b, const InputPort& input, const std::string& name) {
            return b.get().ExportInput(input, name);
          },
          py::arg("input"), py::arg("name") = "", "Makes `input` an input of the diagram; returns its index.")
      .def(
          "ConnectInput", [](DiagramBuilderHandle& b, int diagram_input, const InputPort& input) {
            b.get().ConnectInput(diagram_input, input);
          },
          py::arg("diagram_input"), py::arg("input"), "Feeds the exported diagram input `diagram_input` to `input` too.")
      .def(
          "ExportOutput", [](DiagramBuilderHandle& b, const OutputPort& output, const std::string& name) {
            return b.get().ExportOutput(output, name);
          },
          py::arg("output"), py::arg("name") = "", "Makes `output` an output of the diagram; returns its index.")
      .def(
          "Build",
          [](DiagramBuilderHandle& b) {
            b.diagram = std::shared_ptr<Diagram>(b.get().Build());
            b.builder.reset();
            return b.diagram;
          },
          "Validates and builds the diagram (ValueError/RuntimeError naming systems and ports otherwise).");
}

SimulatorConfig MakeSimulatorConfig(const std::string& integrator, double rtol, double atol, double max_step,
                                    double fixed_step) {
  SimulatorConfig config;
  config.integrator = ParseIntegratorScheme(integrator);
  config.rtol = rtol;
  config.atol = atol;
  config.max_step = max_step;
  config.fixed_step = fixed_step;
  return config;
}

py::dict StatusDict(const SimulatorStatus& status) {
  py::dict d;
  d["terminated"] = status.terminated();
  d["time"] = status.time;
  d["system_path"] = status.system_path;
  d["event_name"] = status.event_name;
  d["message"] = status.message;
  d["text"] = FormatSimulatorStatus(status);
  return d;
}

void BindSimulator(py::module_& m) {
  py::class_<Simulator>(m, "Simulator", "Simulates a System in its own Context (diagrams/simulator.h).")
      .def(py::init([](const System& system, const std::string& integrator, double rtol, double atol, double max_step,
                       double fixed_step) {
             return std::make_unique<Simulator>(system, nullptr,
                                                MakeSimulatorConfig(integrator, rtol, atol, max_step, fixed_step));
           }),
           py::arg("system"), py::arg("integrator") = "cvode-bdf", py::arg("rtol") = 1e-6, py::arg("atol") = 1e-8,
           py::arg("max_step") = 0.0, py::arg("fixed_step") = 1e-3, py::keep_alive<1, 2>(),
           "integrator: cvode-bdf, cvode-adams, arkode-erk, rk4 or dopri5; tolerances of the adaptive methods; "
           "max_step [s] (0: none); fixed_step [s] of rk4.")
      .def("Initialize", &Simulator::Initialize, py::call_guard<py::gil_scoped_release>(),
           "Prepares the integrator at the context's time (call again after changing the state).")
      .def(
          "AdvanceTo",
          [](Simulator& s, double t) {
            SimulatorStatus status;
            {
              py::gil_scoped_release release;
              status = s.AdvanceTo(t);
            }
            return StatusDict(status);
          },
          py::arg("t_final"),
          "Advances to t_final [s] (GIL released); returns {'terminated', 'time', 'system_path', 'event_name', "
          "'message', 'text'}.")
      .def("get_context", &Simulator::get_context, kInternal, "The context being simulated.")
      .def("get_mutable_context", &Simulator::get_mutable_context, kInternal, "The context, writable.")
      .def_property_readonly("integrator_name", &Simulator::get_integrator_name, "The method's name, e.g. 'CVODE BDF'.");
}

}  // namespace

void BindDiagrams(py::module_& m) {
  BindPorts(m);
  BindContext(m);
  BindSystem(m);
  BindBuilder(m);
  BindSimulator(m);
}

}  // namespace safedock::python
