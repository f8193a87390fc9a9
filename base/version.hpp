#pragma once
/// @file version.hpp
/// @brief The program's version, from project(pulvis VERSION ...) in CMakeLists.txt (its one
/// home; base/CMakeLists.txt passes it as PULVIS_VERSION).

#include <string_view>

namespace pulvis {

inline constexpr std::string_view kVersion = PULVIS_VERSION;

} // namespace pulvis
