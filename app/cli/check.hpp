#pragma once
/// @file check.hpp
/// @brief `pulvis check`: what a scene implies, without running it.

#include "app/scene/scene.hpp"

#include <string>

namespace pulvis::app {

/// Human-readable report (one item per line).
[[nodiscard]] std::string check_report(const Scene& scene);
/// The same as JSON.
[[nodiscard]] std::string check_report_json(const Scene& scene);

} // namespace pulvis::app
