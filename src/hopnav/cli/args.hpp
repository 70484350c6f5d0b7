#pragma once
#include <cstdint>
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
  // The same within [min, max], else an error naming the option and range.
  double number(const std::string& name, double fallback, double min, double max) const;
  std::int64_t integer(const std::string& name, std::int64_t fallback, std::int64_t min, std::int64_t max) const;
  // "a,b,c" (one word) or "a b c" (several): the items, each one of `allowed`
  // when that is not empty; `fallback` (comma-separated) when absent.
  std::vector<std::string> list(const std::string& name, const std::string& fallback,
                                const std::vector<std::string>& allowed = {}) const;
  // Exactly `count` comma-separated numbers ("52.80,12.68").
  std::vector<double> numbers(const std::string& name, size_t count) const;

 private:
  std::map<std::string, std::vector<std::string>> values_;
};

// `text` as a finite number, else an error naming `what`.
double parse_number(const std::string& text, const std::string& what);

// Runs a program's body (on huge pages: cli/huge_pages.hpp); any exception
// becomes "NAME: message" on stderr and `error_exit`, so no program dies
// with an uncaught exception.
int run_main(const char* name, int argc, char** argv, const std::function<int(int, char**)>& body,
             int error_exit = 1);

}  // namespace hopnav::cli
