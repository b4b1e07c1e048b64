#pragma once
/// @file
/// InputPort: a named vector input of a System.

#include <string>

#include <Eigen/Core>

namespace safedock {

class Context;
class System;

/// A named, fixed-size vector input of a System. Owned by its System; obtain it with
/// System::get_input_port() or System::GetInputPort().
class InputPort {
 public:
  InputPort(const InputPort&) = delete;
  InputPort& operator=(const InputPort&) = delete;

  /// The port's name, unique among the system's input ports.
  const std::string& get_name() const { return name_; }
  /// The port's index among the system's input ports.
  int get_index() const { return index_; }
  /// Number of elements of the vector the port carries.
  int size() const { return size_; }
  /// The System that owns the port.
  const System& get_system() const { return *system_; }

  /// The value arriving at the port in `context` (the owning system's context):
  /// the fixed value, or the connected output's value, computed if out of date.
  const Eigen::VectorXd& Eval(const Context& context) const;
  /// Fixes the port's value in `context`; the size must match.
  void FixValue(Context* context, const Eigen::Ref<const Eigen::VectorXd>& value) const;
  /// "input port 'name' of system 'path'", for messages.
  std::string GetDescription() const;

 private:
  friend class System;
  InputPort(const System* system, int index, std::string name, int size)
      : system_(system), index_(index), name_(std::move(name)), size_(size) {}

  const System* system_;
  int index_;
  std::string name_;
  int size_;
};

}  // namespace safedock
