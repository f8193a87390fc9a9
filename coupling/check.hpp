#pragma once
/// @file check.hpp
/// @brief `pulvis check`: what a scene implies, without running it.

#include "coupling/scene.hpp"

#include <string>

namespace pulvis::coupling {

/// Human-readable report (one item per line).
[[nodiscard]] std::string check_report(const Scene& scene);
/// The same as JSON.
[[nodiscard]] std::string check_report_json(const Scene& scene);

} // namespace pulvis::coupling
