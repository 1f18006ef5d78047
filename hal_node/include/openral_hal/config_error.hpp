#ifndef OPENRAL_HAL__CONFIG_ERROR_HPP_
#define OPENRAL_HAL__CONFIG_ERROR_HPP_

#include <stdexcept>
#include <string>

namespace openral::hal
{

/// Thrown by configuration code only (never on the tick path). The message names the file,
/// the offending field and what was expected.
/// The node exits 2 on it.
class ConfigError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// A real-time option that --require-rt demanded and the system refused: setup only; the node
/// exits 3 on it.
class RealtimeError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

}  // namespace openral::hal

#endif  // OPENRAL_HAL__CONFIG_ERROR_HPP_
