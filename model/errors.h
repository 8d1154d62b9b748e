// SPDX-License-Identifier: BSD-3-Clause
// The error of bad input: one or more messages, each naming the file, the line and the key path
// (or the option) and what was expected. The command line maps it to exit code 2, the Python
// module to ValueError. The physics throws it for settings it cannot run with; the loaders
// (io/input.h) collect every problem they find in an ErrorList before throwing.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace subsim {

class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<std::string> messages)
      : std::runtime_error(join(messages)), messages_(std::move(messages)) {}
  const std::vector<std::string>& messages() const { return messages_; }

 private:
  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? "\n" : "") + v[i];
    return s;
  }
  std::vector<std::string> messages_;
};

class ErrorList {
 public:
  void add(std::string msg) { msgs_.push_back(std::move(msg)); }
  bool empty() const { return msgs_.empty(); }
  void throw_if_any() const {
    if (!msgs_.empty()) throw InputError(msgs_);
  }

 private:
  std::vector<std::string> msgs_;
};

}  // namespace subsim
