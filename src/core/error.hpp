// Typed errors. Libraries throw these; the CLI maps them to exit codes (DESIGN.md):
// InputError -> 2 (bad file, option or value), RunError -> 3 (the run itself failed).
#pragma once
#include <stdexcept>
#include <string>

namespace core {

// Bad input: a file, an option or a value. `where` names it ("scan.jpg", "--bin-mm",
// "profile.toml:12: species[1].colour"); the message says what is wrong with it.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& where, const std::string& what);
  const std::string& where() const { return where_; }
  // what is wrong, without the name in front: to say it again of another name
  const std::string& message() const { return message_; }

 private:
  std::string where_, message_;
};

// A run that started but could not produce a trustworthy answer.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace core
