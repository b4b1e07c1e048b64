#pragma once
/// @file
/// AbstractValue: a type-erased, clonable value held by a Context (abstract state and
/// per-context scratch storage such as logs).

#include <memory>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <utility>

namespace safedock {

/// A value of some C++ type, known only at run time. Contexts hold non-numeric state
/// (random generators, logs) this way so that they can be cloned without knowing it.
class AbstractValue {
 public:
  virtual ~AbstractValue() = default;
  /// A deep copy.
  virtual std::unique_ptr<AbstractValue> Clone() const = 0;
  /// The dynamic type of the held value.
  virtual const std::type_info& type() const = 0;

  /// The held value; throws std::logic_error if it is not of type T.
  template <class T>
  const T& get_value() const;
  /// The held value, mutable; throws std::logic_error if it is not of type T.
  template <class T>
  T& get_mutable_value();
  /// The held value if it is of type T, else null.
  template <class T>
  const T* maybe_get_value() const;

 protected:
  [[noreturn]] void ThrowBadCast(const std::type_info& requested) const;
};

/// An AbstractValue holding a T (copy-constructible).
template <class T>
class Value final : public AbstractValue {
 public:
  /// Holds a copy of `value`.
  explicit Value(T value) : value_(std::move(value)) {}
  std::unique_ptr<AbstractValue> Clone() const override {
    return std::make_unique<Value<T>>(value_);
  }
  const std::type_info& type() const override { return typeid(T); }
  /// The held value.
  const T& get() const { return value_; }
  /// The held value, mutable.
  T& get_mutable() { return value_; }

 private:
  T value_;
};

// Value<T> is final, so comparing the dynamic type is the whole check (and a
// fraction of a dynamic_cast's cost: scratch values are read on every evaluation).
template <class T>
const T& AbstractValue::get_value() const {
  if (typeid(*this) == typeid(Value<T>)) return static_cast<const Value<T>*>(this)->get();
  ThrowBadCast(typeid(T));
}

template <class T>
const T* AbstractValue::maybe_get_value() const {
  if (typeid(*this) != typeid(Value<T>)) return nullptr;
  return &static_cast<const Value<T>*>(this)->get();
}

template <class T>
T& AbstractValue::get_mutable_value() {
  if (typeid(*this) == typeid(Value<T>)) return static_cast<Value<T>*>(this)->get_mutable();
  ThrowBadCast(typeid(T));
}

}  // namespace safedock
