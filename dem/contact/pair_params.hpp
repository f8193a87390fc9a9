#pragma once
/// @file pair_params.hpp
/// @brief Parameters of a pair of materials, mixed once per scene by the models' own rules.
///
/// PairParams holds what every law needs (effective moduli, friction, the restitution target,
/// the conduction coefficient) and, as bases, the `Params` struct of every registered model that
/// declares one (once each: models may share one, as the rolling models share mu_r). Mixing: the
/// common part here (effective moduli of effective_moduli.hpp, friction as the arithmetic mean,
/// restitution as the mean of the two targets, conduction of conduction.hpp), then the `mix` of
/// each model of the scene's law.

#include "dem/contact/conduction.hpp"
#include "dem/contact/contact_laws.hpp"
#include "dem/contact/damping_limit.hpp"
#include "dem/contact/material.hpp"
#include "dem/contact/overlap_core.hpp"

#include <cstddef>
#include <vector>

namespace pulvis::dem {

struct CommonPairParams {
  double e_star      = 0; ///< effective Young's modulus E* [Pa]
  double g_star      = 0; ///< effective shear modulus G* [Pa]
  double mu          = 0; ///< sliding friction [-]
  double restitution = 1; ///< target restitution (mean of the two materials'), for the damping
  /// Conduction: H = conduction * a, conduction = 4 k_eff (a_real/a_sim) [W/(m K)].
  double conduction = 0;
  /// The stiff core beyond the onset depth (overlap_core.hpp): it stands for the material the
  /// soft law stands in for, at the stiffness the step integrates, and softens with it (soften).
  OverlapCore core;
  /// The largest damping the step integrates (damping_limit.hpp); not softened either.
  DampingLimit damping_limit;
};

namespace detail {
template <class M> struct ParamsOf { using type = TypeList<>; };
template <class M>
requires requires {
  typename M::Params;
}
struct ParamsOf<M> {
  using type = TypeList<typename M::Params>;
};
template <class Done, class Todo> struct Unique;
template <class Done> struct Unique<Done, TypeList<>> { using type = Done; };
template <class... D, class T, class... Rest> struct Unique<TypeList<D...>, TypeList<T, Rest...>> {
  using type = typename Unique<
      std::conditional_t<(std::is_same_v<T, D> || ...), TypeList<D...>, TypeList<D..., T>>,
      TypeList<Rest...>>::type;
};
template <class Models> struct ModelParams;
template <class... M> struct ModelParams<TypeList<M...>> {
  using type = typename Unique<TypeList<>, ConcatT<typename ParamsOf<M>::type...>>::type;
};
template <class... P> struct ComposeParams : CommonPairParams, P... {};
} // namespace detail

struct PairParams
    : Apply<detail::ComposeParams, typename detail::ModelParams<AllContactModels>::type>::type {};

/// Mixes the parameters of two materials for the scene's contact models.
[[nodiscard]] PairParams mix(const Material& a, const Material& b, const ContactModels& models,
                             const ConductionOptions& heat = {});

/// What `pulvis check` reports of a pair: E*, G*, mu, then each chosen model's own parameters;
/// r and m: a reference particle's radius [m] and mass [kg] (for speed-dependent quantities).
[[nodiscard]] PairReport report_pair(const ContactModels& models, const PairParams& p, double r,
                                     double m);

/// The dashpots of the scene's law for pair p at overlap xi (effective radius r_star, reduced mass
/// m_star) at step dt, the damping limit included: what `pulvis check` weighs against the step.
[[nodiscard]] Dashpots dashpots_of(const ContactModels& models, const PairParams& p, double xi,
                                   double r_star, double m_star, double dt);

/// E*(T) softening of a pair: every modulus and stiffness times f (each model scales its own).
void soften(PairParams& p, double f);

/// Table of mixed parameters for every pair of materials, indexed [i * n + j].
class PairTable {
public:
  PairTable() = default;
  /// `core` and `max_overlap_fraction`: the stiff core of every pair (overlap_core.hpp);
  /// `damping`: the damping limit (damping_limit.hpp); the defaults have neither.
  PairTable(const std::vector<Material>& materials, const ContactModels& models,
            const ConductionOptions& heat = {}, const OverlapCoreSettings& core = {},
            double max_overlap_fraction = 1, const DampingLimitSettings& damping = {});
  [[nodiscard]] const PairParams& operator()(std::size_t i, std::size_t j) const {
    return table_[i * n_ + j];
  }
  [[nodiscard]] std::size_t n() const { return n_; }

private:
  std::size_t             n_ = 0;
  std::vector<PairParams> table_;
};

} // namespace pulvis::dem
