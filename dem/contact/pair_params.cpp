#include "dem/contact/pair_params.hpp"

#include <cmath>
#include <variant>

namespace pulvis::dem {

namespace {
double restitution_of(const Material& m) {
  return m.damping.restitution > 0 ? m.damping.restitution : 1.0;
}

template <class Law>
PairParams mix_for(const Material& a, const Material& b, const ConductionOptions& heat) {
  PairParams p;
  p.e_star      = effective_youngs(a, b);
  p.g_star      = effective_shear(a, b);
  p.mu          = 0.5 * (a.friction + b.friction);
  p.restitution = 0.5 * (restitution_of(a) + restitution_of(b));
  for_each_type(typename Law::models{}, [&]<class M>() {
    if constexpr (requires { M::template mix<Law>(a, b, p); })
      M::template mix<Law>(a, b, p);
  });
  p.conduction = conduction_coefficient(a, b, p.e_star, heat);
  return p;
}
} // namespace

PairParams mix(const Material& a, const Material& b, const ContactModels& models,
               const ConductionOptions& heat) {
  return std::visit([&]<class Law>(const Law&) { return mix_for<Law>(a, b, heat); },
                    make_contact_law(models));
}

PairReport report_pair(const ContactModels& models, const PairParams& p, double r, double m) {
  PairReport out{{"effective_youngs_Pa", "E*", p.e_star},
                 {"effective_shear_Pa", "G*", p.g_star},
                 {"friction", "mu", p.mu}};
  models.for_each_chosen([&]<class Role, class M>() {
    if constexpr (requires { M::report(p, r, m, out); })
      M::report(p, r, m, out);
  });
  return out;
}

void soften(PairParams& p, double f) {
  p.e_star *= f;
  p.g_star *= f;
  // The core stands for the real material, which softens by the same law: its spring by f, its
  // dashpot by sqrt(f) (the same damping ratio).
  p.core.w_dt *= std::sqrt(f);
  for_each_type(AllContactModels{}, [&]<class M>() {
    if constexpr (requires { M::soften(p, f); })
      M::soften(p, f);
  });
}

PairTable::PairTable(const std::vector<Material>& materials, const ContactModels& models,
                     const ConductionOptions& heat, const OverlapCoreSettings& core,
                     double max_overlap_fraction, const DampingLimitSettings& damping)
    : n_(materials.size()), table_(n_ * n_) {
  std::visit(
      [&]<class Law>(const Law&) {
        for (std::size_t i = 0; i < n_; ++i)
          for (std::size_t j = i; j < n_; ++j) {
            PairParams p       = mix_for<Law>(materials[i], materials[j], heat);
            p.core             = make_overlap_core(core, max_overlap_fraction, p.restitution);
            p.damping_limit    = make_damping_limit(damping);
            table_[i * n_ + j] = table_[j * n_ + i] = p;
          }
      },
      make_contact_law(models));
}

Dashpots dashpots_of(const ContactModels& models, const PairParams& p, double xi, double r_star,
                     double m_star, double dt) {
  return std::visit(
      [&]<class Law>(const Law&) { return Law::dashpots_at(p, xi, r_star, m_star, dt); },
      make_contact_law(models));
}

} // namespace pulvis::dem
