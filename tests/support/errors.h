// The message of the InputError a piece of code throws, for the tests of bad input.
#pragma once
#include <gtest/gtest.h>

#include <exception>
#include <string>

#include "common/error.h"

namespace phrisim::support {

// What the InputError `f` throws says ("<no error>" and a test failure when it throws
// nothing or another exception).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return "<no error>";
  }
  ADD_FAILURE() << "no error thrown";
  return "<no error>";
}

}  // namespace phrisim::support
