// Test helpers for the errors that name the problem: what a call throws, and a check that its
// message mentions the file or option.
#pragma once

#include <gtest/gtest.h>

#include <exception>
#include <functional>
#include <stdexcept>
#include <string>

namespace mbtrack::testing {

/// The message of the std::exception `fn` throws, or "(no exception)".
inline std::string MessageOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

/// Expects `fn` to throw std::runtime_error whose message contains `part`.
template <typename Fn>
void ExpectErrorMentions(Fn fn, const std::string& part) {
  try {
    fn();
    ADD_FAILURE() << "no exception; expected one mentioning " << part;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

}  // namespace mbtrack::testing
