#include "dem/contact/contact_scene.hpp"

#include <fmt/format.h>

#include <set>
#include <string>

namespace pulvis::dem {

ContactModels read_contact_models(const SceneNode& contact) {
  ContactModels models;
  for_each_type(ContactRoles{}, [&]<class Role>() {
    using Choice           = RoleChoice<Role>;
    const std::string name = contact.choice(std::string(Role::key), Choice::name_strings(),
                                            std::string(Choice{}.name()));
    models.get<Role>()     = *Choice::parse(name);
  });
  try {
    (void)make_contact_law(models);
  } catch (const Error& e) {
    // Say which models the scene left at their defaults (a refusal of one the user never wrote
    // is otherwise a riddle), and which choices of each role would make the law valid with the
    // others as they are.
    std::string defaults, fixes;
    for_each_type(ContactRoles{}, [&]<class Role>() {
      using Choice = RoleChoice<Role>;
      if (!contact.has(std::string(Role::key)))
        defaults += fmt::format("{}`{}: {}`", defaults.empty() ? "" : ", ", Role::key,
                                models.get<Role>().name());
      std::string valid;
      for (const auto& name : Choice::name_strings()) {
        ContactModels other = models;
        other.get<Role>()   = *Choice::parse(name);
        bool accepted       = true;
        try {
          (void)make_contact_law(other);
        } catch (const Error&) {
          accepted = false;
        }
        if (accepted)
          valid += fmt::format("{}{}", valid.empty() ? "" : " or ", name);
      }
      if (!valid.empty())
        fixes += fmt::format("{}`{}: {}`", fixes.empty() ? "" : "; ", Role::key, valid);
    });
    contact.fail("",
                 fmt::format("{}{}{}", e.what(),
                             defaults.empty()
                                 ? ""
                                 : fmt::format(" (defaults, not given in the scene: {})", defaults),
                             fixes.empty() ? ""
                                           : fmt::format(". Choices that make it valid, each "
                                                         "with the rest as it is: {}",
                                                         fixes)));
  }
  return models;
}

void read_model_keys(const SceneNode& material, const ContactModels& models, Material& m) {
  std::set<std::string_view> chosen;
  models.for_each_chosen([&]<class Role, class M>() {
    if constexpr (requires { M::material_keys; })
      for (const MaterialKey& key : M::material_keys) {
        chosen.insert(key.name);
        const std::string k(key.name);
        if (key.field)
          key.field(m) = material.number(k, key.field(m), key.range);
        else if (material.has(k))
          m.properties[k] = material.number(k, key.range);
      }
  });
  // A key of a model the scene did not choose would be ignored: refuse it, naming the models.
  for_each_type(ContactRoles{}, [&]<class Role>() {
    for_each_type(typename Role::models{}, [&]<class M>() {
      if constexpr (requires { M::material_keys; })
        for (const MaterialKey& key : M::material_keys)
          if (!chosen.contains(key.name) && material.has(std::string(key.name)))
            material.fail(
                std::string(key.name),
                fmt::format("is read by `{}: {}` ({}); this scene uses `{}: {}` (contact.{})",
                            Role::key, M::name, key.description, Role::key,
                            models.get<Role>().name(), Role::key));
    });
  });
  models.for_each_chosen([&]<class Role, class M>() {
    if constexpr (requires { M::check_material(material, m); })
      M::check_material(material, m);
  });
}

} // namespace pulvis::dem
