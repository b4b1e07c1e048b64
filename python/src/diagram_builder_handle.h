#pragma once
/// @file
/// DiagramBuilderHandle: the Python DiagramBuilder. Python never owns a block: a block
/// is created inside the builder (DiagramBuilder.AddSystem(cls, ...) calls
/// `_add_<cls>`), the Python object returned refers to it and keeps the handle alive,
/// and the handle keeps the built diagram alive, so a block's Python object stays
/// valid before and after Build().

#include <memory>
#include <stdexcept>

#include "safedock/diagrams/diagram.h"
#include "safedock/diagrams/diagram_builder.h"

namespace safedock::python {

/// Owns a DiagramBuilder until Build(), then (shared with Python) the Diagram it built.
struct DiagramBuilderHandle {
  std::unique_ptr<DiagramBuilder> builder;  ///< null after Build()
  std::shared_ptr<Diagram> diagram;         ///< null before Build()

  /// The builder; throws std::logic_error (RuntimeError) once built.
  DiagramBuilder& get() {
    if (!builder) throw std::logic_error("this DiagramBuilder has already built its diagram; make a new one");
    return *builder;
  }
};

}  // namespace safedock::python
