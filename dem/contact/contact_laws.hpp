#pragma once
/// @file contact_laws.hpp
/// @brief What the registry (models.hpp) generates: every valid combination of one model per role
/// as a ContactLaw (the std::variant the solver visits once per step, outside the loops), the
/// scene's choice, the factory and the names.
///
/// A combination is valid unless one of its models says otherwise with
///   template <class Law> static constexpr bool compatible();
/// (and a `requirement` string for the message). No combination is listed by hand.

#include "dem/contact/contact_law.hpp"
#include "dem/contact/models.hpp"

#include <string>
#include <tuple>
#include <type_traits>
#include <variant>

namespace pulvis::dem {

namespace detail {
template <class M, class Law> constexpr bool model_accepts() {
  if constexpr (requires { M::template compatible<Law>(); })
    return M::template compatible<Law>();
  else
    return true;
}
template <class Combo> struct LawOf;
template <class... M> struct LawOf<TypeList<M...>> { using type = ContactLaw<M...>; };
template <class Law> struct IsValid;
template <class... M> struct IsValid<ContactLaw<M...>> {
  static constexpr bool value = (model_accepts<M, ContactLaw<M...>>() && ...);
};
template <class Combos> struct LawsOf;
template <class... C> struct LawsOf<TypeList<C...>> {
  using type = TypeList<typename LawOf<C>::type...>;
};
template <class Roles> struct AllCombos;
template <class... R> struct AllCombos<TypeList<R...>> {
  using type = typename Product<typename R::models...>::type;
};
template <class Roles> struct ChoiceTuple;
template <class... R> struct ChoiceTuple<TypeList<R...>> {
  using type = std::tuple<RoleChoice<R>...>;
};
} // namespace detail

/// Every combination of the registry's models, valid or not.
using AllContactLaws =
    typename detail::LawsOf<typename detail::AllCombos<ContactRoles>::type>::type;
/// The valid ones: what a scene can run.
using ValidContactLaws = typename Filter<detail::IsValid, AllContactLaws>::type;
using AnyContactLaw    = typename Apply<std::variant, ValidContactLaws>::type;

/// Every model of every role, once each.
template <class Roles> struct AllModelsOf;
template <class... R> struct AllModelsOf<TypeList<R...>> {
  using type = ConcatT<typename R::models...>;
};
using AllContactModels = typename AllModelsOf<ContactRoles>::type;

/// A scene's choice of one model per role (defaults: the first model of each list).
class ContactModels {
public:
  template <class Role> [[nodiscard]] RoleChoice<Role>& get() {
    return std::get<RoleChoice<Role>>(choices_);
  }
  template <class Role> [[nodiscard]] const RoleChoice<Role>& get() const {
    return std::get<RoleChoice<Role>>(choices_);
  }
  /// Sets the role of model M to M.
  template <class M> ContactModels& set() {
    static_assert(IndexOf<M, AllContactModels>::value < AllContactModels::size,
                  "the model is not in the registry (models.hpp)");
    for_each_type(ContactRoles{}, [&]<class Role>() {
      if constexpr (IndexOf<M, typename Role::models>::value < Role::models::size)
        get<Role>() = RoleChoice<Role>::template of<M>();
    });
    return *this;
  }
  /// True if the scene chose model M.
  template <class M> [[nodiscard]] bool uses() const {
    bool yes = false;
    for_each_type(ContactRoles{}, [&]<class Role>() {
      if constexpr (IndexOf<M, typename Role::models>::value < Role::models::size)
        yes = get<Role>().template is<M>();
    });
    return yes;
  }
  /// Calls f.template operator()<Role, Model>() for each role and its chosen model.
  template <class F> void for_each_chosen(F&& f) const {
    for_each_type(ContactRoles{}, [&]<class Role>() {
      get<Role>().visit([&]<class M>() { f.template operator()<Role, M>(); });
    });
  }
  /// "normal: hertz, damping: viscoelastic, ..."
  [[nodiscard]] std::string describe() const;

  friend bool operator==(const ContactModels&, const ContactModels&) = default;

private:
  typename detail::ChoiceTuple<ContactRoles>::type choices_;
};

/// The choice of one role, by name.
using NormalChoice   = RoleChoice<NormalRole>;
using DampingChoice  = RoleChoice<DampingRole>;
using RollingChoice  = RoleChoice<RollingRole>;
using TwistingChoice = RoleChoice<TwistingRole>;

/// The default choice with the given models in their roles: choose<Hertz, RestitutionDamping>().
template <class... M> [[nodiscard]] ContactModels choose() {
  ContactModels c;
  (c.set<M>(), ...);
  return c;
}

/// The law of a scene's choice; throws Error naming the model whose requirement fails.
[[nodiscard]] AnyContactLaw make_contact_law(const ContactModels& choice);

/// The registry as text, for `pulvis models`: each role with its YAML key and its models (the
/// default first), each model with its description and the material keys it reads.
[[nodiscard]] std::string registry_report();

/// The choice a law stands for.
template <class Law> [[nodiscard]] ContactModels models_of() {
  return []<class... M>(TypeList<M...>) { return choose<M...>(); }(typename Law::models{});
}

} // namespace pulvis::dem
