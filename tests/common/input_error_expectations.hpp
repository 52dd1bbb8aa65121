#pragma once
// Asserting the one-line InputError every reader promises: "FILE:LINE: what" (line 0: "FILE: what").
#include <gtest/gtest.h>

#include <cstddef>
#include <functional>
#include <string>

#include "pdrnav/common/error.hpp"

namespace pdrnav::testing {

// Runs f, expects an InputError at `line` whose message names the file, the line and `what`.
inline void expect_input_error(const std::function<void()>& f, const std::string& path, std::size_t line,
                               const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no InputError, expected line " << line << ": " << what;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), line) << e.what();
    const std::string prefix = line == 0 ? path + ": " : path + ":" + std::to_string(line) + ": ";
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

}  // namespace pdrnav::testing
