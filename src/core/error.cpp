#include "core/error.hpp"

namespace core {

InputError::InputError(const std::string& where, const std::string& what)
    : std::runtime_error(where.empty() ? what : where + ": " + what), where_(where), message_(what) {}

}  // namespace core
