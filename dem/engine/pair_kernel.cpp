/// @file pair_kernel.cpp
/// @brief The blocked, vectorised particle-particle contact kernel (design: pair_kernel.hpp).
///
/// Built with -fno-math-errno -fno-trapping-math -ffp-contract=off (dem/CMakeLists.txt): sqrt
/// without the errno branch, no exceptions assumed from the selected-away lanes, no fused
/// multiply-add. NaN and Inf still propagate as IEEE says (this is not -ffast-math).
///
/// Why no `#pragma omp simd`: with it GCC 12 privatises the Vec3 temporaries into per-lane arrays
/// whose loads it then will not if-convert; the plain loop over the block's own arrays vectorises
/// (check with -fopt-info-vec: "loop vectorized" at the loop of evaluate_block).

#include "dem/engine/pair_kernel.hpp"

#include "dem/clumps/bodies.hpp"

#include "dem/contact/conduction.hpp"
#include "dem/contact/contact_law.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>

namespace pulvis::dem {
namespace {

// evaluate_block is compiled three times on x86-64 (AVX-512, AVX2, generic) and the loader picks
// the best the CPU has. A build that already targets AVX2 (PULVIS_NATIVE) needs no clones;
// -DPULVIS_NO_SIMD_CLONES keeps only the build's own target (to test the SSE2 path).
// flatten: the law must be inlined whole into the loop, or the loop cannot be vectorised.
#if defined(__x86_64__) && !defined(__AVX2__) && !defined(PULVIS_NO_SIMD_CLONES)
#define PULVIS_SIMD_CLONES __attribute__((flatten, target_clones("avx512f", "avx2", "default")))
#else
#define PULVIS_SIMD_CLONES __attribute__((flatten))
#endif

/// A block of touching contacts, structure of arrays (about 24 KB, on the stack: stays in L1).
struct ContactBlock {
  static constexpr std::size_t kSize = 64;
  /// Pass 1 appends without a branch: it always writes slot n, then counts it if it touches.
  static constexpr std::size_t kSlots = kSize + 1;

  std::size_t n = 0;
  // Pass 1: the pair and its separation.
  std::uint32_t k[kSlots], i[kSlots], j[kSlots];
  double        dx[kSlots], dy[kSlots], dz[kSlots], d2[kSlots];
  // Pass 2 inputs, gathered from the particles and the list.
  double ri[kSize], rj[kSize];               // radii
  double mi[kSize], mj[kSize];               // 1/m
  double ii[kSize], ij[kSize];               // 1/I
  double dvx[kSize], dvy[kSize], dvz[kSize]; // v_i - v_j
  double wix[kSize], wiy[kSize], wiz[kSize]; // omega_i
  double wjx[kSize], wjy[kSize], wjz[kSize]; // omega_j
  double sx[kSize], sy[kSize], sz[kSize];    // tangential spring, in and out
  double mx[kSize], my[kSize], mz[kSize]; // rolling torque history, in and out (if the law has one)
  double tw[kSize];                       // twist history, in and out (if the law has one)
  PairParams prm[kSize];                  // only filled when the block mixes material pairs
  // Pass 2 outputs.
  double fx[kSize], fy[kSize], fz[kSize];    // force on i
  double tix[kSize], tiy[kSize], tiz[kSize]; // torque on i
  double tjx[kSize], tjy[kSize], tjz[kSize]; // torque on j
  double scale[kSize]; // pair_depth_scale: the depth limit's and the stiff core's length [m]
  double ovl[kSize];   // overlap [m]; after depth_block, overlap / scale
  double rad[kSize];   // contact radius a, for conduction
  // Laws that act beyond contact (ContactLaw::reaches): in contact before and after this step,
  // as 0/1 doubles: a bool array in the loop leaves GCC 12 without a vector type for it, and the
  // whole adhesive law would run scalar (5x slower, tests/bench/dense_bed.cpp --cohesion).
  double bonded[kSize], contact[kSize];
  // Laws that solve for the contact radius first (ContactLaw::radius_first): pass 2b's first
  // loop leaves the distance, 1/(r_i + r_j) and the radius here.
  double dist[kSize], inv_rsum[kSize], a[kSize];
};

/// The first loop of pass 2b for a law that solves for its contact radius (ContactLaw::
/// radius_first): the distance and the radius of every contact of the block. The radius is a
/// chain of dependent roots and divisions (jkr.hpp); inside the whole law's loop body the
/// processor cannot overlap the chains of two contacts, in this short loop it overlaps many
/// (the JKR law on the same contacts: +30 % -> +21 % over Hertz, docs/performance.md).
template <class Law, bool kUniform>
PULVIS_SIMD_CLONES void radius_block(ContactBlock& b, const PairParams uniform) {
  const std::size_t n = b.n;
  for (std::size_t c = 0; c < n; ++c) {
    const PairParams& pp = kUniform ? uniform : b.prm[c];
    const double      ri = b.ri[c], rj = b.rj[c];
    const double      dist     = std::sqrt(b.d2[c]);
    const double      inv_rsum = 1.0 / (ri + rj);
    ContactState      s;
    s.overlap = ri + rj - dist;
    s.r_star  = ri * rj * inv_rsum;
    if constexpr (Law::reaches)
      s.bonded = b.bonded[c] != 0;
    b.dist[c]     = dist;
    b.inv_rsum[c] = inv_rsum;
    b.a[c]        = Law::radius(pp, s);
  }
}

/// Pass 2b: the contact law on every contact of the block, one SIMD lane per contact.
/// kUniform: all contacts of the block have the parameters `uniform` (one material pair).
template <class Law, bool kUniform>
PULVIS_SIMD_CLONES void evaluate_block(ContactBlock& b, const PairParams uniform, double dt) {
  constexpr bool    kRollingHistory = Law::rolling_type::history;
  constexpr bool    kTwist          = Law::twisting_type::active;
  const std::size_t n               = b.n;
  for (std::size_t c = 0; c < n; ++c) {
    const PairParams& pp = kUniform ? uniform : b.prm[c];
    // Geometry and kinematics of the contact, seen from i.
    const Vec3   d{b.dx[c], b.dy[c], b.dz[c]};
    const double ri = b.ri[c], rj = b.rj[c];
    const double rsum     = ri + rj;
    const double dist     = Law::radius_first ? b.dist[c] : std::sqrt(b.d2[c]);
    const double inv_rsum = Law::radius_first ? b.inv_rsum[c] : 1.0 / rsum;
    const Vec3   wi{b.wix[c], b.wiy[c], b.wiz[c]};
    const Vec3   wj{b.wjx[c], b.wjy[c], b.wjz[c]};
    ContactState s;
    s.n         = select(dist > 0, d * (1.0 / (dist > 0 ? dist : 1.0)), Vec3{0, 0, 1});
    s.overlap   = rsum - dist;
    s.r_star    = ri * rj * inv_rsum;
    s.m_star    = 1.0 / (b.mi[c] + b.mj[c]);
    s.arm_i     = ri * (1 - s.overlap * inv_rsum);
    s.arm_j     = rj * (1 - s.overlap * inv_rsum);
    s.v_rel     = Vec3{b.dvx[c], b.dvy[c], b.dvz[c]} - cross(wi * s.arm_i + wj * s.arm_j, s.n);
    s.omega_rel = wi - wj;
    s.inv_inertia_sum = b.ii[c] + b.ij[c];
    s.depth_scale     = b.scale[c];
    if constexpr (Law::reaches)
      s.bonded = b.bonded[c] != 0;

    // ---- per-contact law: force, torques, history (add further per-contact physics here) ----
    ContactHistory h;
    h.spring = {b.sx[c], b.sy[c], b.sz[c]};
    if constexpr (kRollingHistory)
      h.rolling = {b.mx[c], b.my[c], b.mz[c]};
    if constexpr (kTwist)
      h.twist = b.tw[c];
    const ContactResult r = Law::evaluate_given(pp, s, h, dt, Law::radius_first ? b.a[c] : 0.0);
    // ---- end of the per-contact law ----

    b.fx[c] = r.force.x, b.fy[c] = r.force.y, b.fz[c] = r.force.z;
    b.tix[c] = r.torque_i.x, b.tiy[c] = r.torque_i.y, b.tiz[c] = r.torque_i.z;
    b.tjx[c] = r.torque_j.x, b.tjy[c] = r.torque_j.y, b.tjz[c] = r.torque_j.z;
    b.sx[c] = h.spring.x, b.sy[c] = h.spring.y, b.sz[c] = h.spring.z;
    if constexpr (kRollingHistory)
      b.mx[c] = h.rolling.x, b.my[c] = h.rolling.y, b.mz[c] = h.rolling.z;
    if constexpr (kTwist)
      b.tw[c] = h.twist;
    b.ovl[c] = s.overlap;
    b.rad[c] = r.radius;
    if constexpr (Law::reaches)
      b.contact[c] = r.contact ? 1.0 : 0.0;
  }
}

/// Each contact's depth against the smaller particle's size (a clump's, not its sub-sphere's):
/// its own loop, so that the division is made a vector at a time (in the scatter loop it held up
/// every contact).
PULVIS_SIMD_CLONES void depth_block(ContactBlock& b) {
  const std::size_t n = b.n;
  for (std::size_t c = 0; c < n; ++c)
    b.ovl[c] /= b.scale[c];
}

/// Frozen pairs in contact (pair_forces' rest_below) of a law whose contact radius is the
/// geometric sqrt(r* xi) (no adhesion, no radius of its own: Hertz, the linear spring), for their
/// conduction: pass 1 appends them, rest_block computes their radii a vector at a time (one
/// pair's chain of a root, a division and a root overlaps the others'; scalar, one pair after
/// the other, it was most of the time a frozen bed cost), and BlockRunner::scatter_rest makes
/// their links and heat sums in the order they came.
struct RestBlock {
  static constexpr std::size_t kSize = 64;
  std::size_t                  n     = 0;
  std::uint32_t                i[kSize + 1], j[kSize + 1]; // one slot more: the branch-free append
  double                       d2[kSize + 1], ri[kSize], rj[kSize], a[kSize];
};

template <class Law> PULVIS_SIMD_CLONES void rest_block(RestBlock& b, const PairParams uniform) {
  const std::size_t n = b.n;
  for (std::size_t c = 0; c < n; ++c) {
    ContactState s;
    s.overlap = b.ri[c] + b.rj[c] - std::sqrt(b.d2[c]);
    s.r_star  = b.ri[c] * b.rj[c] / (b.ri[c] + b.rj[c]);
    b.a[c]    = Law::at_rest(uniform, s).radius; // geometric: the parameters do not enter
  }
}

/// Passes 2 and 3 for one block; owns the running sums of the current particle i.
template <class Law> class BlockRunner {
public:
  BlockRunner(ParticleStore& p, NeighborList& list, const PairTable& pairs, double dt,
              PairHeat* heat, const double* size)
      : p_(p), list_(list), pairs_(pairs), dt_(dt), heat_(heat),
        soften_(heat && heat->settings->softening), links_only_(heat && heat->links_only),
        sums_(heat && !links_only_ ? heat->sums : nullptr),
        links_(heat && (heat->record_links || links_only_) ? heat->links : nullptr),
        size_(size ? size : p.radius.data()) {}

  ContactBlock block;
  RestBlock    rest;
  PairStats    stats;
  /// Frozen pairs go through `rest` (geometric radius, no softening needed).
  static constexpr bool kRestBlock = !Law::reaches && !Law::radius_first;

  /// The frozen pairs of `rest`: their radii, then links and sums.
  void flush_rest() {
    RestBlock& b = rest;
    for (std::size_t c = 0; c < b.n; ++c)
      b.ri[c] = p_.radius[b.i[c]], b.rj[c] = p_.radius[b.j[c]];
    rest_block<Law>(b, pairs_(p_.material[b.i[0]], p_.material[b.j[0]]));
    for (std::size_t c = 0; c < b.n; ++c) {
      const PairParams& pp = pairs_(p_.material[b.i[c]], p_.material[b.j[c]]);
      if (pp.conduction > 0)
        conduct(b.i[c], b.j[c], contact_conductance(pp.conduction, b.a[c]));
    }
    b.n = 0;
  }

  void flush() {
    gather();
    if (uniform_) {
      if constexpr (Law::radius_first)
        radius_block<Law, true>(block, *first_);
      evaluate_block<Law, true>(block, *first_, dt_);
    } else {
      if constexpr (Law::radius_first)
        radius_block<Law, false>(block, *first_);
      evaluate_block<Law, false>(block, *first_, dt_);
    }
    if (links_only_) {
      scatter_links();
    } else {
      depth_block(block);
      scatter();
    }
    block.n = 0;
  }

  /// Adds the sums of the last particle (call once, after the last flush).
  void finish() {
    if (cur_ != kNone)
      add_sums(cur_, fi_, ti_, qi_, hi_);
  }

  /// A listed pair of two frozen particles (pair_forces' rest_below), at squared distance d2:
  /// its touching flag and count, and with heat its link, as scatter makes them for a pair in
  /// motion (the link in list order among the pass's others; the same in links_only).
  void at_rest(std::uint32_t i, std::uint32_t j, double d2, std::uint8_t& touch) {
    const PairParams* pp = &pairs_(p_.material[i], p_.material[j]);
    ContactState      s;
    const double      ri = p_.radius[i], rj = p_.radius[j];
    s.overlap = ri + rj - std::sqrt(d2);
    s.r_star  = ri * rj / (ri + rj);
    if constexpr (Law::reaches)
      s.bonded = touch != 0;
    if (!(Law::reaches || s.overlap > 0)) {
      touch = 0;
      return;
    }
    PairParams soft;
    if (soften_ && Law::radius_first) { // JKR's radius depends on E*(T_ij); Hertz's does not
      soft = *pp;
      heat_->softening->apply(*heat_->settings, soft,
                              0.5 * (p_.temperature[i] + p_.temperature[j]));
    }
    const ContactResult r = Law::at_rest(soften_ && Law::radius_first ? soft : *pp, s);
    touch                 = r.contact;
    stats.n_contacts += r.contact;
    if (!(heat_ && r.contact && pp->conduction > 0))
      return;
    conduct(i, j, contact_conductance(pp->conduction, r.radius));
  }

  /// The link of a frozen pair (i, j) of conductance hc, and its heat sums.
  void conduct(std::uint32_t i, std::uint32_t j, double hc) {
    const std::uint32_t jo = p_.owner(j);
    if (links_)
      links_->emplace_back(i, jo, hc);
    if (sums_) {
      const double q = hc * (p_.temperature[jo] - p_.temperature[i]);
      sums_->rate[i] += q;
      sums_->conductance[i] += hc;
      sums_->rate[jo] -= q;
      sums_->conductance[jo] += hc;
      sums_->turnover += std::abs(q);
    }
  }

private:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  void add_sums(std::uint32_t i, const Vec3& f, const Vec3& t, double q, double h) {
    p_.force[i] += f;
    p_.torque[i] += t;
    if (sums_) {
      sums_->rate[i] += q;
      sums_->conductance[i] += h;
    }
  }

  /// Pass 2a: partner state and histories into the block's arrays.
  void gather() {
    ContactBlock& b = block;
    first_          = &pairs_(p_.material[b.i[0]], p_.material[b.j[0]]);
    bool same       = true;
    for (std::size_t c = 0; c < b.n; ++c) {
      const std::uint32_t i = b.i[c], j = b.j[c];
      b.ri[c] = p_.radius[i], b.rj[c] = p_.radius[j];
      b.scale[c] = pair_depth_scale(size_[i], size_[j], b.ri[c], b.rj[c]);
      b.mi[c] = p_.inv_mass[i], b.mj[c] = p_.inv_mass[j];
      b.ii[c] = p_.inv_inertia[i], b.ij[c] = p_.inv_inertia[j];
      const Vec3 dv = p_.v[i] - p_.v[j];
      b.dvx[c] = dv.x, b.dvy[c] = dv.y, b.dvz[c] = dv.z;
      const Vec3 wi = p_.omega[i], wj = p_.omega[j];
      b.wix[c] = wi.x, b.wiy[c] = wi.y, b.wiz[c] = wi.z;
      b.wjx[c] = wj.x, b.wjy[c] = wj.y, b.wjz[c] = wj.z;
      const PairHistory& h = list_.history(b.k[c]);
      b.sx[c] = h.spring.x, b.sy[c] = h.spring.y, b.sz[c] = h.spring.z;
      if constexpr (Law::rolling_type::history)
        b.mx[c] = h.rolling.x, b.my[c] = h.rolling.y, b.mz[c] = h.rolling.z;
      if constexpr (Law::twisting_type::active)
        b.tw[c] = list_.twist(b.k[c]);
      if constexpr (Law::reaches)
        b.bonded[c] = list_.touching(b.k[c]) != 0 ? 1.0 : 0.0;
      const PairParams* pp = &pairs_(p_.material[i], p_.material[j]);
      same                 = same && pp == first_;
      prm_[c]              = pp;
    }
    uniform_ = same && !soften_;
    if (!uniform_)
      for (std::size_t c = 0; c < b.n; ++c)
        b.prm[c] = *prm_[c];
    if (soften_) // E*(T_ij) at the contact's mean temperature, floored (heat.hpp)
      for (std::size_t c = 0; c < b.n; ++c)
        heat_->softening->apply(*heat_->settings, b.prm[c],
                                0.5 * (p_.temperature[b.i[c]] + p_.temperature[b.j[c]]));
  }

  /// Pass 3 of PairHeat::links_only: the block's links, nothing else.
  void scatter_links() {
    const ContactBlock& b = block;
    for (std::size_t c = 0; c < b.n; ++c) {
      if constexpr (Law::reaches)
        if (b.contact[c] == 0)
          continue;
      if (prm_[c]->conduction > 0)
        links_->emplace_back(b.i[c], p_.owner(b.j[c]),
                             contact_conductance(prm_[c]->conduction, b.rad[c]));
    }
  }

  /// Pass 3: forces and torques to i and j, histories back to the list. i's own sums are kept
  /// apart and added when the next particle starts, as the scalar loop did. The running sums
  /// (i's, the largest depth, the heat turnover) live in locals for the loop: as members they
  /// could alias the force and heat arrays for the compiler, and each contact's store to force[j]
  /// forced them through memory, a chain of dependent loads and stores (the largest depth alone
  /// was 17 % of this function's samples).
  void scatter() {
    const ContactBlock& b       = block;
    Vec3* const         force   = p_.force.data();
    Vec3* const         torque  = p_.torque.data();
    const double* const temp    = heat_ ? p_.temperature.data() : nullptr;
    double* const       rate    = sums_ ? sums_->rate : nullptr;
    double* const       conduct = sums_ ? sums_->conductance : nullptr;
    std::uint32_t       cur     = cur_;
    Vec3                fi = fi_, ti = ti_;
    double              qi = qi_, hi = hi_, turnover = 0;
    double              max_depth  = stats.max_overlap;
    std::size_t         n_contacts = 0;
    // The links are written in place (ThermalLink is left unset by the resize): a push_back per
    // contact kept the vector's end in memory, a load and a store on every link.
    const std::size_t first   = links_ ? links_->size() : 0;
    std::size_t       n_links = 0;
    if (links_)
      links_->resize(first + b.n);
    ThermalLink* const link = links_ ? links_->data() + first : nullptr;
    for (std::size_t c = 0; c < b.n; ++c) {
      const std::uint32_t i = b.i[c], j = b.j[c];
      if (i != cur) {
        if (cur != kNone)
          add_sums(cur, fi, ti, qi, hi);
        cur = i;
        fi = ti = Vec3{};
        qi = hi = 0;
      }
      const Vec3 f{b.fx[c], b.fy[c], b.fz[c]};
      fi += f;
      ti += Vec3{b.tix[c], b.tiy[c], b.tiz[c]};
      force[j] -= f;
      torque[j] += Vec3{b.tjx[c], b.tjy[c], b.tjz[c]};
      PairHistory& h = list_.history(b.k[c]);
      h.spring       = {b.sx[c], b.sy[c], b.sz[c]};
      if constexpr (Law::rolling_type::history)
        h.rolling = {b.mx[c], b.my[c], b.mz[c]};
      if constexpr (Law::twisting_type::active)
        list_.twist(b.k[c]) = b.tw[c];
      max_depth = std::max(max_depth, b.ovl[c]);
      if constexpr (Law::reaches) { // a pair within reach: in contact or not
        const bool contact     = b.contact[c] != 0;
        list_.touching(b.k[c]) = contact;
        n_contacts += contact;
        if (!contact)
          continue;
      }
      if (heat_ && prm_[c]->conduction > 0) {
        const std::uint32_t jo = p_.owner(j);
        const double        hc = contact_conductance(prm_[c]->conduction, b.rad[c]);
        if (link)
          link[n_links++] = {i, jo, hc};
        if (rate) { // the integrator's first pass over the links, done here (heat_integrator.hpp)
          const double q = hc * (temp[jo] - temp[i]);
          qi += q;
          hi += hc;
          rate[jo] -= q;
          conduct[jo] += hc;
          turnover += std::abs(q);
        }
      }
    }
    if constexpr (!Law::reaches)
      n_contacts = b.n;
    if (links_)
      links_->resize(first + n_links);
    cur_ = cur, fi_ = fi, ti_ = ti, qi_ = qi, hi_ = hi;
    stats.max_overlap = max_depth;
    stats.n_contacts += n_contacts;
    if (sums_)
      sums_->turnover += turnover;
  }

  ParticleStore&            p_;
  NeighborList&             list_;
  const PairTable&          pairs_;
  double                    dt_;
  PairHeat*                 heat_;
  bool                      soften_;
  bool                      links_only_; // PairHeat::links_only
  PairHeatSums*             sums_;
  std::vector<ThermalLink>* links_; // where the links go (null: not recorded this step)
  const double*             size_;  // ParticleStore::radius, or size_radii() with clumps
  const PairParams*         prm_[ContactBlock::kSize];
  const PairParams*         first_   = nullptr; // parameters of the block's first contact
  bool                      uniform_ = true;    // all contacts of the block have *first_
  std::uint32_t             cur_     = kNone;
  Vec3                      fi_, ti_;
  double                    qi_ = 0, hi_ = 0; // i's heat rate and conductance sums (with sums_)
};

template <class Law>
PairStats pair_forces_of(ParticleStore& p, NeighborList& list, const PairTable& pairs, double dt,
                         PairHeat* heat, double reach, const double* size, double rest_below) {
  BlockRunner<Law> run(p, list, pairs, dt, heat, size);
  ContactBlock&    b = run.block;
  // Pass 1: collect the touching pairs. Raw pointers and a local count: the flag stores are
  // char stores, which could alias anything, and would force reloads of members and vectors.
  const Vec3*          x        = p.x.data();
  const double*        radius   = p.radius.data();
  const std::uint32_t* offsets  = list.offsets().data();
  const std::uint32_t* partner  = list.partners().data();
  std::uint8_t*        touching = list.touching_flags().data();
  PairHistory*         history  = list.histories().data();
  double*              twist    = Law::twisting_type::active ? list.twists().data() : nullptr;
  std::size_t          n        = 0;
  for (std::size_t i = 0; i < p.n_local; ++i) {
    const Vec3   xi      = x[i];
    const double ri      = radius[i];
    const bool   at_rest = xi.z < rest_below; // frozen: its pairs with frozen partners rest
    for (std::uint32_t k = offsets[i], end = offsets[i + 1]; k < end; ++k) {
      const std::uint32_t j = partner[k];
      const Vec3          d = xi - x[j];
      if (at_rest && x[j].z < rest_below) {
        if constexpr (BlockRunner<Law>::kRestBlock) {
          RestBlock&         r  = run.rest;
          const double       d2 = norm2(d);
          const double       rs = ri + radius[j];
          const std::uint8_t in = !(d2 >= rs * rs);
          touching[k]           = in;
          run.stats.n_contacts += in;
          r.i[r.n] = std::uint32_t(i), r.j[r.n] = j, r.d2[r.n] = d2;
          r.n += in & (heat != nullptr);
          if (r.n == RestBlock::kSize)
            run.flush_rest();
        } else {
          run.at_rest(std::uint32_t(i), j, norm2(d), touching[k]);
        }
        continue;
      }
      const double       rsum  = ri + radius[j] + (Law::reaches ? reach : 0.0);
      const double       d2    = norm2(d);
      const std::uint8_t touch = !(d2 >= rsum * rsum);
      // A law that reaches beyond contact collects every pair within reach and keeps the flags
      // itself (pass 3); a pair that left the reach while in contact forgets its history here.
      // Bitwise, not &&: a branch on `touch` itself would be taken at random (most listed pairs
      // touch, many do not) and cost more than the pass's arithmetic.
      if (Law::reaches ? ((touch ^ 1u) & touching[k]) != 0 : touch != touching[k]) {
        touching[k] = touch;
        if (!touch) {
          history[k] = PairHistory{};
          if constexpr (Law::twisting_type::active)
            twist[k] = 0;
        }
      }
      b.k[n] = k, b.i[n] = std::uint32_t(i), b.j[n] = j;
      b.dx[n] = d.x, b.dy[n] = d.y, b.dz[n] = d.z, b.d2[n] = d2;
      n += touch;
      if (n == ContactBlock::kSize) {
        b.n = n;
        run.flush();
        n = 0;
      }
    }
  }
  b.n = n;
  if (n > 0)
    run.flush();
  if (run.rest.n > 0)
    run.flush_rest();
  run.finish();
  return run.stats;
}

} // namespace

PairStats pair_forces(const AnyContactLaw& law, ParticleStore& p, NeighborList& list,
                      const PairTable& pairs, double dt, PairHeat* heat, double reach,
                      const double* size, double rest_below) {
  return std::visit(
      [&]<class Law>(const Law&) {
        return pair_forces_of<Law>(p, list, pairs, dt, heat, reach, size, rest_below);
      },
      law);
}

} // namespace pulvis::dem
