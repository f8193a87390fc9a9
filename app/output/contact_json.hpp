#pragma once
/// @file contact_json.hpp
/// @brief The scene's contact models as JSON, {role: model} in role order, for `pulvis check` and
/// summary.json.

#include "dem/contact/contact_laws.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace pulvis::app {

[[nodiscard]] inline nlohmann::ordered_json contact_law_json(const dem::ContactModels& models) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  models.for_each_chosen(
      [&]<class Role, class M>() { j[std::string(Role::key)] = std::string(M::name); });
  return j;
}

} // namespace pulvis::app
