#pragma once
/// @file contact_scene.hpp
/// @brief The `contact:` section and the contact models' material keys of a scene, read from the
/// registry (models.hpp): one key per role, whose values are the names of its models, and the
/// material keys the chosen models declare (MaterialKey).

#include "dem/contact/contact_laws.hpp"
#include "dem/contact/material.hpp"

#include "base/scene_node.hpp"

namespace pulvis::dem {

/// Reads the role keys of `contact` (each optional, default the role's first model) and checks
/// that the combination is valid. Does not finish() the node (it has other keys).
[[nodiscard]] ContactModels read_contact_models(const SceneNode& contact);

/// Reads the material keys of the chosen models into m (typed fields or m.properties), refuses
/// keys that only unchosen models read (naming them), and runs the models' material checks.
void read_model_keys(const SceneNode& material, const ContactModels& models, Material& m);

} // namespace pulvis::dem
