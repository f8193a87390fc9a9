#pragma once
/// @file contact_json.hpp
/// @brief The scene's contact models as JSON, {role: model}, for `pulvis check` and summary.json.

#include "dem/contact/contact_laws.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace pulvis::coupling {

[[nodiscard]] inline nlohmann::json contact_law_json(const dem::ContactModels& models) {
  nlohmann::json j = nlohmann::json::object();
  models.for_each_chosen(
      [&]<class Role, class M>() { j[std::string(Role::key)] = std::string(M::name); });
  return j;
}

} // namespace pulvis::coupling
