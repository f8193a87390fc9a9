#pragma once
/// @file model_list.hpp
/// @brief Compile-time lists of contact models and the choice of one model per role.
///
/// A role (normal, damping, tangential, rolling, twisting) is a struct with a YAML key and a
/// TypeList of the models that can fill it (models.hpp). A scene picks one model per role by
/// name; RoleChoice keeps that pick as an index into the list, and everything else (the YAML
/// values accepted, their error messages, to_string, the dispatch of contact_laws.hpp) is derived
/// from the list, so that adding a model is one file plus one line in models.hpp.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace pulvis::dem {

template <class... T> struct TypeList { static constexpr std::size_t size = sizeof...(T); };

/// Concatenation of type lists.
template <class... L> struct Concat;
template <> struct Concat<> { using type = TypeList<>; };
template <class... A> struct Concat<TypeList<A...>> { using type = TypeList<A...>; };
template <class... A, class... B, class... Rest>
struct Concat<TypeList<A...>, TypeList<B...>, Rest...> {
  using type = typename Concat<TypeList<A..., B...>, Rest...>::type;
};
template <class... L> using ConcatT = typename Concat<L...>::type;

/// Applies a template to the types of a list: Apply<std::variant, TypeList<A, B>> = variant<A, B>.
template <template <class...> class T, class L> struct Apply;
template <template <class...> class T, class... A> struct Apply<T, TypeList<A...>> {
  using type = T<A...>;
};

/// Cartesian product: every TypeList<a, b, ...> with a from the first list, b from the second...
template <class... L> struct Product;
template <> struct Product<> { using type = TypeList<TypeList<>>; };
template <class... A, class... Rest> struct Product<TypeList<A...>, Rest...> {
private:
  template <class X, class Tuples> struct Prepend;
  template <class X, class... T> struct Prepend<X, TypeList<T...>> {
    template <class U> struct One;
    template <class... U> struct One<TypeList<U...>> { using type = TypeList<X, U...>; };
    using type = TypeList<typename One<T>::type...>;
  };
  using tail = typename Product<Rest...>::type;

public:
  using type = ConcatT<typename Prepend<A, tail>::type...>;
};

/// Keeps the types T of a list for which Pred<T>::value holds.
template <template <class> class Pred, class L> struct Filter;
template <template <class> class Pred, class... T> struct Filter<Pred, TypeList<T...>> {
  using type = ConcatT<std::conditional_t<Pred<T>::value, TypeList<T>, TypeList<>>...>;
};

/// Index of T in a list (the size of the list if absent).
template <class T, class L> struct IndexOf;
template <class T, class... U> struct IndexOf<T, TypeList<U...>> {
  static constexpr std::size_t value = [] {
    constexpr bool same[] = {std::is_same_v<T, U>..., false};
    std::size_t    k      = 0;
    while (k < sizeof...(U) && !same[k])
      ++k;
    return k;
  }();
};

/// The model a scene picked for a role: an index into Role::models.
template <class Role> class RoleChoice {
public:
  using models = typename Role::models;

  /// The role's default, the first model of its list.
  constexpr RoleChoice() = default;

  template <class M> [[nodiscard]] static constexpr RoleChoice of() {
    static_assert(IndexOf<M, models>::value < models::size, "the model is not of this role");
    RoleChoice c;
    c.index_ = IndexOf<M, models>::value;
    return c;
  }
  template <class M> [[nodiscard]] constexpr bool is() const {
    return index_ == IndexOf<M, models>::value;
  }
  [[nodiscard]] constexpr std::size_t index() const { return index_; }
  [[nodiscard]] std::string_view      name() const { return names()[index_]; }

  /// The names of the role's models, in list order (the YAML values accepted).
  [[nodiscard]] static constexpr auto           names() { return names_of(models{}); }
  [[nodiscard]] static std::vector<std::string> name_strings() {
    std::vector<std::string> out;
    for (auto n : names())
      out.emplace_back(n);
    return out;
  }
  /// The model of that name, if the role has one.
  [[nodiscard]] static std::optional<RoleChoice> parse(std::string_view name) {
    const auto all = names();
    for (std::size_t k = 0; k < all.size(); ++k)
      if (all[k] == name) {
        RoleChoice c;
        c.index_ = k;
        return c;
      }
    return std::nullopt;
  }

  /// Calls f.template operator()<M>() with the chosen model M; returns what it returns.
  template <class F> decltype(auto) visit(F&& f) const { return visit_at<0>(f, models{}); }

  friend constexpr bool operator==(RoleChoice, RoleChoice) = default;

private:
  template <class... M> static constexpr auto names_of(TypeList<M...>) {
    return std::array<std::string_view, sizeof...(M)>{M::name...};
  }
  template <std::size_t K, class F, class First, class... M>
  decltype(auto) visit_at(F& f, TypeList<First, M...>) const {
    if constexpr (sizeof...(M) == 0) {
      return f.template operator()<First>();
    } else {
      if (index_ == K)
        return f.template operator()<First>();
      return visit_at<K + 1>(f, TypeList<M...>{});
    }
  }

  std::size_t index_ = 0;
};

/// Calls f.template operator()<T>() for every type of a list, in order.
template <class... T, class F> constexpr void for_each_type(TypeList<T...>, F&& f) {
  (f.template operator()<T>(), ...);
}

} // namespace pulvis::dem
