#include "safedock/systems/framework/abstract_value.h"

#include <boost/core/demangle.hpp>

namespace safedock {

void AbstractValue::ThrowBadCast(const std::type_info& requested) const {
  throw std::logic_error("AbstractValue: requested a value of type '" +
                         boost::core::demangle(requested.name()) + "' but it holds a '" +
                         boost::core::demangle(type().name()) + "'");
}

}  // namespace safedock
