#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace hopnav::cli {

// "--name value..." and "--flag" arguments. An option takes every following
// word up to the next "--" word; flags are options with no words.
class Args {
 public:
  Args(int argc, char** argv, const std::vector<std::string>& known);

  bool has(const std::string& name) const { return values_.count(name) != 0; }
  std::vector<std::string> all(const std::string& name) const;
  std::string one(const std::string& name, const std::string& fallback = "") const;
  double number(const std::string& name, double fallback) const;

 private:
  std::map<std::string, std::vector<std::string>> values_;
};

// Runs a program's body; any exception becomes "NAME: message" on stderr
// and `error_exit`, so no program dies with an uncaught exception.
int run_main(const char* name, int argc, char** argv, const std::function<int(int, char**)>& body,
             int error_exit = 1);

}  // namespace hopnav::cli
