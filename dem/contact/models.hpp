#pragma once
/// @file models.hpp
/// @brief The registry: every contact model, by role. This list is the one place a model is
/// registered; the dispatch, the pair-kernel instantiations, the YAML values accepted under
/// `contact:`, their error messages, to_string and the `pulvis check` report all follow from it
/// (contact_laws.hpp). To add a model: write its file in dem/contact/models/ (docs/developing.md)
/// and add it to its role's list here. The first model of a list is the role's default.

#include "dem/contact/model_list.hpp"
// Every header of dem/contact/models/, listed by dem/CMakeLists.txt at configure time.
#include "dem/contact/model_headers.hpp"

#include <string_view>

namespace pulvis::dem {

// clang-format off
struct NormalRole {
  static constexpr std::string_view key = "normal";
  static constexpr std::string_view description = "elastic normal force";
  using models = TypeList<Hertz, LinearSpring, Jkr, Dmt>;
};
struct DampingRole {
  static constexpr std::string_view key = "damping";
  static constexpr std::string_view description = "normal and tangential dissipation";
  using models = TypeList<ViscoelasticDamping, RestitutionDamping>;
};
struct TangentialRole {
  static constexpr std::string_view key = "tangential";
  static constexpr std::string_view description = "sliding friction";
  using models = TypeList<CoulombSpring>;
};
struct RollingRole {
  static constexpr std::string_view key = "rolling";
  static constexpr std::string_view description = "rolling resistance";
  using models = TypeList<NoRolling, ConstantTorqueRolling, ElasticPlasticRolling>;
};
struct TwistingRole {
  static constexpr std::string_view key = "twisting";
  static constexpr std::string_view description = "resistance to spin about the normal";
  using models = TypeList<NoTwisting, TwistingFriction>;
};
struct VanDerWaalsRole {
  static constexpr std::string_view key = "van_der_waals";
  static constexpr std::string_view description = "attraction between particles that do not touch";
  using models = TypeList<NoVanDerWaals, HamakerVanDerWaals>;
};
// clang-format on

/// The roles, in the order a contact law evaluates them.
using ContactRoles =
    TypeList<NormalRole, DampingRole, TangentialRole, RollingRole, TwistingRole, VanDerWaalsRole>;

} // namespace pulvis::dem
