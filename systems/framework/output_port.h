#pragma once
/// @file
/// OutputPort: a named vector output of a System.

#include <string>

#include <Eigen/Core>

namespace safedock {

class Context;
class System;

/// A named, fixed-size vector output of a System. Its value is computed on demand and
/// cached in the Context until time, state, parameters or inputs change.
class OutputPort {
 public:
  OutputPort(const OutputPort&) = delete;
  OutputPort& operator=(const OutputPort&) = delete;

  /// The port's name, unique among the system's output ports.
  const std::string& get_name() const { return name_; }
  /// The port's index among the system's output ports.
  int get_index() const { return index_; }
  /// Number of elements of the vector the port carries.
  int size() const { return size_; }
  /// The System that owns the port.
  const System& get_system() const { return *system_; }

  /// The port's value in `context` (the owning system's context), computed once per
  /// change of the context and cached.
  const Eigen::VectorXd& Eval(const Context& context) const;
  /// "output port 'name' of system 'path'", for messages.
  std::string GetDescription() const;

 private:
  friend class System;
  OutputPort(const System* system, int index, std::string name, int size)
      : system_(system), index_(index), name_(std::move(name)), size_(size) {}

  const System* system_;
  int index_;
  std::string name_;
  int size_;
};

}  // namespace safedock
