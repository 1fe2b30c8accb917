// Output names derived from user files (scenario and sweep names, axis values) must not escape the
// output folder: names are sanitised to one path component and joins are checked.
#pragma once

#include <string>

namespace ffd::eval {

// One safe path component: characters outside [A-Za-z0-9._-] become '_', leading dots are
// dropped (no "..", no hidden files), at most 100 characters; "" becomes "unnamed".
std::string SanitizeName(const std::string& name);

// `dir` / SanitizeName(name); throws std::runtime_error if the result is not inside `dir`
// (it cannot be after sanitising; the check guards future edits).
std::string SafeJoin(const std::string& dir, const std::string& name);

// Creates `dir` and its parents; throws std::runtime_error naming it.
void EnsureDirectory(const std::string& dir);

}  // namespace ffd::eval
