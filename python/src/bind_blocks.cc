// The library's blocks in Python. A block class has no Python constructor: it is made
// inside a builder, `builder.AddSystem(safedock.Gain, -2.0, 1, "kp")`, which calls the
// builder's `_add_Gain(...)` defined here (the arguments of the C++ constructor).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "diagram_builder_handle.h"
#include "numpy_conversions.h"
#include "policies.h"
#include "safedock/diagrams/docking/docking_diagram.h"
#include "safedock/systems/control/dwell_time_activation.h"
#include "safedock/systems/control/funnel_blend.h"
#include "safedock/systems/control/funnel_controller.h"
#include "safedock/systems/control/funnel_function.h"
#include "safedock/systems/control/funnel_monitor.h"
#include "safedock/systems/control/sampled_policy.h"
#include "safedock/systems/control/tracking_error.h"
#include "safedock/systems/control/trajectory_source.h"
#include "safedock/systems/primitives/adder.h"
#include "safedock/systems/primitives/clock.h"
#include "safedock/systems/primitives/constant_vector_source.h"
#include "safedock/systems/primitives/demultiplexer.h"
#include "safedock/systems/primitives/gain.h"
#include "safedock/systems/primitives/integrator.h"
#include "safedock/systems/primitives/multiplexer.h"
#include "safedock/systems/primitives/running_maximum_sink.h"
#include "safedock/systems/primitives/saturation.h"
#include "safedock/systems/primitives/vector_log_sink.h"
#include "safedock/systems/primitives/zero_order_hold.h"
#include "safedock/systems/satellite/satellite_plant.h"

namespace py = pybind11;

namespace safedock::python {
namespace {

// Registers block class `Block` (no constructor) and the builder's `_add_<name>` that
// runs `add(builder, args...)`; the returned block keeps the builder (and so its diagram) alive.
template <class Block, class Add, class... Extra>
void DefBlock(py::module_& m, const char* name, const char* doc, Add add, const Extra&... extra) {
  py::class_<Block, System, std::shared_ptr<Block>>(m, name, doc);
  py::object builder = m.attr("DiagramBuilder");
  builder.attr((std::string("_add_") + name).c_str()) =
      py::cpp_function(add, py::name((std::string("_add_") + name).c_str()), py::is_method(builder),
                       py::sibling(py::getattr(builder, (std::string("_add_") + name).c_str(), py::none())),
                       py::return_value_policy::reference_internal, extra...);
}

// A funnel from `phi`: a number (a constant funnel, phi [1/rad]) or a DockingScenario (its funnel).
FunnelFunction FunnelFrom(py::handle phi) {
  if (py::isinstance<DockingScenario>(phi)) return MakeScenarioFunnel(phi.cast<DockingScenario>());
  return FunnelFunction::Constant(phi.cast<double>());
}

void BindSources(py::module_& m) {
  DefBlock<Gain>(m, "Gain", "y = k u (a scalar k for `size` inputs).",
                 [](DiagramBuilderHandle& b, double k, int size, const std::string& name) {
                   return b.get().AddSystem<Gain>(k, size, name);
                 },
                 py::arg("k"), py::arg("size"), py::arg("name") = "");
  DefBlock<Adder>(m, "Adder", "y = u_0 + ... + u_{n-1}.",
                  [](DiagramBuilderHandle& b, int num_inputs, int size, const std::string& name) {
                    return b.get().AddSystem<Adder>(num_inputs, size, name);
                  },
                  py::arg("num_inputs"), py::arg("size"), py::arg("name") = "");
  DefBlock<Integrator>(m, "Integrator", "x' = u, y = x (initial value `initial`).",
                       [](DiagramBuilderHandle& b, py::handle initial, const std::string& name) {
                         return b.get().AddSystem<Integrator>(ToFiniteVector(initial, "initial"), name);
                       },
                       py::arg("initial"), py::arg("name") = "");
  DefBlock<Clock>(m, "Clock", "y = scale t.",
                  [](DiagramBuilderHandle& b, double scale, const std::string& name) {
                    return b.get().AddSystem<Clock>(scale, name);
                  },
                  py::arg("scale") = 1.0, py::arg("name") = "clock");
  DefBlock<ConstantVectorSource>(m, "ConstantVectorSource", "y = value.",
                                 [](DiagramBuilderHandle& b, py::handle value, const std::string& name) {
                                   return b.get().AddSystem<ConstantVectorSource>(ToFiniteVector(value, "value"), name);
                                 },
                                 py::arg("value"), py::arg("name") = "");
}

void BindRoutingAndSinks(py::module_& m) {
  DefBlock<Multiplexer>(m, "Multiplexer", "Stacks inputs of the given sizes into one output.",
                        [](DiagramBuilderHandle& b, const std::vector<int>& sizes, const std::string& name) {
                          return b.get().AddSystem<Multiplexer>(sizes, name);
                        },
                        py::arg("sizes"), py::arg("name") = "");
  DefBlock<Demultiplexer>(m, "Demultiplexer", "Splits one input into outputs of the given sizes.",
                          [](DiagramBuilderHandle& b, const std::vector<int>& sizes, const std::string& name) {
                            return b.get().AddSystem<Demultiplexer>(sizes, name);
                          },
                          py::arg("sizes"), py::arg("name") = "");
  DefBlock<Saturation>(m, "Saturation", "y = clip(u, lower, upper).",
                       [](DiagramBuilderHandle& b, py::handle lower, py::handle upper, const std::string& name) {
                         const Eigen::VectorXd lo = ToFiniteVector(lower, "lower");
                         return b.get().AddSystem<Saturation>(lo, ToFiniteVector(upper, static_cast<int>(lo.size()), "upper"),
                                                              name);
                       },
                       py::arg("lower"), py::arg("upper"), py::arg("name") = "");
  DefBlock<ZeroOrderHold>(m, "ZeroOrderHold", "Samples u every `period` s from `offset` and holds it.",
                          [](DiagramBuilderHandle& b, double period, int size, double offset, const std::string& name) {
                            return b.get().AddSystem<ZeroOrderHold>(period, size, offset, name);
                          },
                          py::arg("period"), py::arg("size"), py::arg("offset") = 0.0, py::arg("name") = "");
  DefBlock<RunningMaximumSink>(m, "RunningMaximumSink", "Keeps the running maximum of each input element.",
                               [](DiagramBuilderHandle& b, int size, const std::string& name) {
                                 return b.get().AddSystem<RunningMaximumSink>(size, name);
                               },
                               py::arg("size"), py::arg("name") = "");
  DefBlock<VectorLogSink>(m, "VectorLogSink", "Logs its input every `publish_period` s (0: every step).",
                          [](DiagramBuilderHandle& b, int size, double publish_period, const std::string& name) {
                            return b.get().AddSystem<VectorLogSink>(size, publish_period, name);
                          },
                          py::arg("size"), py::arg("publish_period") = 0.0, py::arg("name") = "");
}

// VectorLogSink.GetLog(context): the log as arrays.
void BindLogAccess() {
  py::type::of<VectorLogSink>().attr("GetLog") = py::cpp_function(
      [](const VectorLogSink& sink, const Context& context) {
        const VectorLog& log = sink.GetLog(context);
        py::array_t<double> t(log.num_samples());
        py::array_t<double> values({log.num_samples(), log.size()});
        for (int i = 0; i < log.num_samples(); ++i) {
          t.mutable_at(i) = log.time(i);
          for (int j = 0; j < log.size(); ++j) values.mutable_at(i, j) = log.value(i)[j];
        }
        return py::make_tuple(t, values);
      },
      py::is_method(py::type::of<VectorLogSink>()), py::name("GetLog"), py::arg("context"),
      "(t (n,), values (n, size)) logged so far in `context` (the sink's own context).");
}

void BindDockingBlocks(py::module_& m) {
  DefBlock<SatellitePlant>(m, "SatellitePlant",
                           "The free-floating satellite with a two-link arm: input u (9), outputs state (18), y, y_dot.",
                           [](DiagramBuilderHandle& b, const std::optional<DockingScenario>& scenario, const std::string& name) {
                             return b.get().AddSystem<SatellitePlant>(scenario ? scenario->plant : SatelliteParameters{}, name);
                           },
                           py::arg("scenario") = py::none(), py::arg("name") = "satellite");
  DefBlock<TrajectorySource>(m, "TrajectorySource",
                             "The scenario's reference (the paper's or a planned file): outputs y_ref, y_ref_dot, y_ref_ddot.",
                             [](DiagramBuilderHandle& b, const std::optional<DockingScenario>& scenario, const std::string& name) {
                               return b.get().AddSystem<TrajectorySource>(MakeScenarioReference(scenario.value_or(DockingScenario())),
                                                                          name);
                             },
                             py::arg("scenario") = py::none(), py::arg("name") = "reference");
  DefBlock<TrackingError>(m, "TrackingError", "e = y - y_ref, e_dot (m channels).",
                          [](DiagramBuilderHandle& b, int size, const std::string& name) {
                            return b.get().AddSystem<TrackingError>(size, name);
                          },
                          py::arg("size"), py::arg("name") = "tracking_error");
  DefBlock<FunnelController>(m, "FunnelController",
                             "The funnel controller (m channels): outputs u_funnel, e, e1_norm, e2_norm. phi: a number "
                             "(constant funnel, 1/rad) or a DockingScenario.",
                             [](DiagramBuilderHandle& b, int size, py::handle phi, const std::string& name) {
                               return b.get().AddSystem<FunnelController>(size, FunnelFrom(phi), name);
                             },
                             py::arg("size"), py::arg("phi"), py::arg("name") = "funnel_controller");
  DefBlock<FunnelMonitor>(m, "FunnelMonitor", "Measures |e1|, |e2| and stops the run at a funnel exit (stop_at_exit).",
                          [](DiagramBuilderHandle& b, int size, py::handle phi, const std::string& name, bool stop) {
                            return b.get().AddSystem<FunnelMonitor>(size, FunnelFrom(phi), name, stop);
                          },
                          py::arg("size"), py::arg("phi"), py::arg("name") = "funnel_monitor", py::arg("stop_at_exit") = true);
}

void BindFunnelBlocks(py::module_& m) {
  DefBlock<DwellTimeActivation>(m, "DwellTimeActivation", "The seed's dwell-time activation: e2_norm -> alpha.",
                                [](DiagramBuilderHandle& b, double lambda, double dwell_time, const std::string& name) {
                                  return b.get().AddSystem<DwellTimeActivation>(lambda, dwell_time, 4096, name);
                                },
                                py::arg("lambda_"), py::arg("dwell_time"), py::arg("name") = "activation");
  DefBlock<FunnelBlend>(m, "FunnelBlend", "u = alpha u_funnel + u_rl (inputs alpha, u_funnel, u_rl).",
                        [](DiagramBuilderHandle& b, int size, const std::string& name) {
                          return b.get().AddSystem<FunnelBlend>(size, name);
                        },
                        py::arg("size"), py::arg("name") = "safety_filter");
  DefBlock<SampledPolicy>(
      m, "SampledPolicy",
      "Runs a policy every `period` s, clipping to [lower, upper]. policy: a safedock.Policy or a callable obs -> action.",
      [](DiagramBuilderHandle& b, py::handle policy, int observation_size, double period, py::handle lower,
         py::handle upper, std::uint64_t seed, double offset, const std::string& name) {
        const Eigen::VectorXd lo = ToFiniteVector(lower, "lower");
        const Eigen::VectorXd hi = ToFiniteVector(upper, static_cast<int>(lo.size()), "upper");
        return b.get().AddSystem<SampledPolicy>(PolicyFromPython(policy, observation_size, static_cast<int>(lo.size())),
                                                period, lo, hi, seed, offset, name);
      },
      py::arg("policy"), py::arg("observation_size"), py::arg("period"), py::arg("lower"), py::arg("upper"),
      py::arg("seed") = 0, py::arg("offset") = 0.0, py::arg("name") = "sampled_policy");
}

}  // namespace

void BindBlocks(py::module_& m) {
  BindSources(m);
  BindRoutingAndSinks(m);
  BindLogAccess();
  BindDockingBlocks(m);
  BindFunnelBlocks(m);
}

}  // namespace safedock::python
