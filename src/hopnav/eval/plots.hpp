#pragma once
#include <string>
#include <vector>

#include "hopnav/eval/evaluator.hpp"

namespace hopnav {

// The paper's figures as PNG files in `dir`: path.png (ground truth, HOP with
// registered and predicted frames marked apart, optical flow alone, over the
// map), error.png (error over time, every method), scores.png (HOP's MD and
// PSR over time). Returns the files written.
std::vector<std::string> write_plots(const Map& map, const std::vector<MethodReport>& reports, const std::string& dir);

}  // namespace hopnav
