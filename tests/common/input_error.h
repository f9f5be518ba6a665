#pragma once
// Test helper shared by the suites: the message of the sss::InputError an action throws.

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "sss/core/error.h"

namespace sss::test {

// The InputError's message, or "" (and a test failure) when the action does not throw one.
inline std::string InputErrorMessage(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "expected an sss::InputError";
  return "";
}

}  // namespace sss::test
