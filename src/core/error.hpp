#pragma once
// Errors a user can act on. A CaseError names the case-file key it is about, so the message
// always tells the user which line of their file to change.
#include <stdexcept>
#include <string>

namespace granula {

class CaseError : public std::runtime_error {
  public:
    CaseError(std::string key, const std::string& message)
        : std::runtime_error(message), key_(std::move(key)) {}
    const std::string& key() const { return key_; }

  private:
    std::string key_;
};

// A run that cannot go on (NaN, blow-up): the message names the quantity, step and place.
class SimulationError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

} // namespace granula
