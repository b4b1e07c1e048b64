#include "safedock/systems/control/tracking_error.h"

#include <catch2/catch.hpp>

#include "safedock/diagrams/diagram.h"
#include "safedock/diagrams/diagram_builder.h"
#include "safedock/systems/primitives/gain.h"

namespace safedock {
namespace {

TEST_CASE("TrackingError: e = y - y_ref, e_dot = y_dot - y_ref_dot") {
  TrackingError te(3);
  CHECK(te.get_name() == "tracking_error");
  CHECK(te.size() == 3);
  REQUIRE(te.num_input_ports() == 4);
  const char* inputs[] = {"y", "y_dot", "y_ref", "y_ref_dot"};
  for (int i = 0; i < 4; ++i) {
    CHECK(te.get_input_port(i).get_name() == inputs[i]);
    CHECK(te.get_input_port(i).size() == 3);
  }
  CHECK(&te.get_y_input_port() == &te.GetInputPort("y"));
  CHECK(&te.get_y_dot_input_port() == &te.GetInputPort("y_dot"));
  CHECK(&te.get_y_ref_input_port() == &te.GetInputPort("y_ref"));
  CHECK(&te.get_y_ref_dot_input_port() == &te.GetInputPort("y_ref_dot"));
  REQUIRE(te.num_output_ports() == 2);
  CHECK(te.get_e_output_port().get_name() == "e");
  CHECK(te.get_e_output_port().size() == 3);
  CHECK(te.get_e_dot_output_port().get_name() == "e_dot");
  CHECK(te.get_e_dot_output_port().size() == 3);

  auto context = te.CreateDefaultContext();
  context->FixInputPort(0, Eigen::Vector3d(1.5, -2.0, 0.25));    // y
  context->FixInputPort(1, Eigen::Vector3d(0.5, 4.0, -1.0));     // y_dot
  context->FixInputPort(2, Eigen::Vector3d(1.0, 1.0, 1.0));      // y_ref
  context->FixInputPort(3, Eigen::Vector3d(-0.25, 0.0, 0.125));  // y_ref_dot
  // Exact in binary.
  CHECK(te.get_e_output_port().Eval(*context) == Eigen::Vector3d(0.5, -3.0, -0.75));
  CHECK(te.get_e_dot_output_port().Eval(*context) == Eigen::Vector3d(0.75, 4.0, -1.125));
  context->FixInputPort(2, Eigen::Vector3d(1.5, -2.0, 0.25));  // on the reference
  CHECK(te.get_e_output_port().Eval(*context) == Eigen::Vector3d::Zero());
  CHECK(te.get_e_dot_output_port().Eval(*context) == Eigen::Vector3d(0.75, 4.0, -1.125));

  CHECK_THROWS_WITH(TrackingError(0), Catch::Contains("TrackingError") && Catch::Contains("got 0"));
}

TEST_CASE("TrackingError: e depends on y and y_ref only, e_dot on y_dot and y_ref_dot only") {
  const TrackingError te(2);
  // Rows: outputs e, e_dot; columns: inputs y, y_dot, y_ref, y_ref_dot.
  CHECK(te.DirectFeedthroughInputs(0) == std::vector<bool>{true, false, true, false});
  CHECK(te.DirectFeedthroughInputs(1) == std::vector<bool>{false, true, false, true});
}

TEST_CASE("TrackingError: feeding e into y_dot's source is no algebraic loop, into y's is one") {
  {
    // y_dot = -2 e, a proportional law without state: e_dot = -2 (y - y_ref) - y_ref_dot.
    DiagramBuilder b("e_to_y_dot");
    auto* te = b.AddSystem<TrackingError>(2);
    auto* k = b.AddSystem<Gain>(-2.0, 2, "k");
    b.Connect(te->get_e_output_port(), k->get_input_port(0));
    b.Connect(k->get_output_port(0), te->get_y_dot_input_port());
    b.ExportInput(te->get_y_input_port(), "y");
    b.ExportInput(te->get_y_ref_input_port(), "y_ref");
    b.ExportInput(te->get_y_ref_dot_input_port(), "y_ref_dot");
    b.ExportOutput(te->get_e_dot_output_port(), "e_dot");
    const std::unique_ptr<Diagram> diagram = b.Build();
    auto context = diagram->CreateDefaultContext();
    context->FixInputPort(0, Eigen::Vector2d(3.0, 1.0));
    context->FixInputPort(1, Eigen::Vector2d(1.0, 2.0));
    context->FixInputPort(2, Eigen::Vector2d(0.5, -0.5));
    CHECK(diagram->get_output_port(0).Eval(*context) == Eigen::Vector2d(-4.5, 2.5));
  }
  {
    DiagramBuilder b("e_dot_to_y_dot");
    auto* te = b.AddSystem<TrackingError>(2);
    auto* k = b.AddSystem<Gain>(-2.0, 2, "k");
    b.Connect(te->get_e_dot_output_port(), k->get_input_port(0));
    b.Connect(k->get_output_port(0), te->get_y_dot_input_port());
    b.ExportInput(te->get_y_input_port(), "y");
    b.ExportInput(te->get_y_ref_input_port(), "y_ref");
    b.ExportInput(te->get_y_ref_dot_input_port(), "y_ref_dot");
    CHECK_THROWS_WITH(b.Build(), Catch::Contains("algebraic loop"));
  }
  {
    DiagramBuilder b("e_to_y");
    auto* te = b.AddSystem<TrackingError>(2);
    auto* k = b.AddSystem<Gain>(-2.0, 2, "k");
    b.Connect(te->get_e_output_port(), k->get_input_port(0));
    b.Connect(k->get_output_port(0), te->get_y_input_port());
    b.ExportInput(te->get_y_dot_input_port(), "y_dot");
    b.ExportInput(te->get_y_ref_input_port(), "y_ref");
    b.ExportInput(te->get_y_ref_dot_input_port(), "y_ref_dot");
    CHECK_THROWS_WITH(b.Build(), Catch::Contains("algebraic loop"));
  }
}

}  // namespace
}  // namespace safedock
