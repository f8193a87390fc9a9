#include "dem/contact/contact_laws.hpp"

#include "base/error.hpp"

#include <fmt/format.h>

namespace pulvis::dem {

std::string ContactModels::describe() const {
  std::string out;
  for_each_chosen([&]<class Role, class M>() {
    out += fmt::format("{}{}: {}", out.empty() ? "" : ", ", Role::key, M::name);
  });
  return out;
}

namespace {
template <class... L> AnyContactLaw find_law(const ContactModels& choice, TypeList<L...>) {
  AnyContactLaw law;
  bool          found = false;
  ((!found && models_of<L>() == choice ? (law = L{}, found = true) : false), ...);
  if (found)
    return law;
  // Not a valid combination: say which model refuses it.
  std::string why;
  [&]<class... A>(TypeList<A...>) {
    (
        [&]<class Law>() {
          if (!why.empty() || !(models_of<Law>() == choice))
            return;
          for_each_type(typename Law::models{}, [&]<class M>() {
            if constexpr (!detail::model_accepts<M, Law>())
              if (why.empty())
                why = fmt::format("`{}` {}", M::name, M::requirement);
          });
        }.template operator()<A>(),
        ...);
  }(AllContactLaws{});
  throw InputError(fmt::format("contact models {}: {}", choice.describe(), why));
}
} // namespace

std::string registry_report() {
  std::string out;
  for_each_type(ContactRoles{}, [&]<class Role>() {
    out += fmt::format("contact.{}: {}\n", Role::key, Role::description);
    for_each_type(typename Role::models{}, [&]<class M>() {
      const bool first = IndexOf<M, typename Role::models>::value == 0;
      out += fmt::format("  {:<18} {}{}\n", M::name, M::description, first ? " (default)" : "");
      if constexpr (requires { M::material_keys; })
        for (const MaterialKey& key : M::material_keys)
          out += fmt::format("  {:<18}   material key {}: {}\n", "", key.name, key.description);
    });
  });
  return out;
}

AnyContactLaw make_contact_law(const ContactModels& choice) {
  return find_law(choice, ValidContactLaws{});
}

} // namespace pulvis::dem
