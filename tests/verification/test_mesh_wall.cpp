// Mesh wall vs analytic plane: identical rebound for impacts on faces, edges and vertices of the
// triangulation. A triangulated wall must act exactly as the analytic shape it triangulates:
// a sphere dropped on a flat mesh (two triangles, a fan around a vertex, tilted) rebounds with the
// same velocity and spin as from a PlaneGeometry wall wherever it lands; a closed 12-triangle box
// rebounds like BoxGeometry on faces, edges and corners; a concave crease (floor and wall in one
// mesh) gives exactly two contacts, each the plane's. Friction, the tangential spring and elastic-
// plastic rolling resistance are active, so the contact history must carry over as well.
#include "dem/contact/time_step.hpp"
#include "dem/engine/solver.hpp"
#include "dem/walls/wall_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

using namespace pulvis;
using namespace pulvis::dem;

namespace {

constexpr double kR     = 0.5e-3; ///< sphere radius [m]
constexpr double kSpeed = 0.1;    ///< normal impact speed [m/s]
constexpr double kGap   = 0.01 * kR;

using Tris = std::vector<std::array<std::uint32_t, 3>>;

Material glass() {
  Material m;
  m.name                = "glass";
  m.density             = 2500;
  m.youngs_modulus      = 1e7;
  m.poisson_ratio       = 0.3;
  m.friction            = 0.4;
  m.rolling_friction    = 0.05;
  m.damping.restitution = 0.7;
  return m;
}

struct Shot {
  Vec3 x, v, w; ///< initial centre, velocity, angular velocity
};
struct Outcome {
  Vec3 v, w;             ///< after the rebound
  int  max_contacts = 0; ///< most wall contacts at one step
};

/// A sphere that starts kGap from the wall point p with outward normal n, moving onto it at
/// kSpeed plus tangential velocity vt (its component along n is removed), spinning at w.
Shot towards(const Vec3& p, const Vec3& n, const Vec3& vt = {}, const Vec3& w = {}) {
  const Vec3 u = normalized(n);
  return {p + u * (kR + kGap), -kSpeed * u + (vt - u * dot(vt, u)), w};
}

/// Runs the shot against the walls until the sphere has left them for good.
Outcome run(const std::vector<WallGeometry>& walls, const Shot& s) {
  const Material m = glass();
  SolverSettings st;
  st.domain.lower               = {-0.05, -0.05, -0.05};
  st.domain.upper               = {0.05, 0.05, 0.05};
  st.gravity                    = {};
  st.contact                    = choose<Hertz, RestitutionDamping>();
  st.contact.get<RollingRole>() = RollingChoice::of<ElasticPlasticRolling>();
  st.materials                  = {m};
  st.skin                       = 0.1 * kR;
  const double mass             = m.density * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;
  st.dt = hertz_contact_time(mass, kR, effective_youngs(m, m), kSpeed) / 400;
  ParticleStore p;
  p.add(s.x, s.v, kR, m.density, 0, 0);
  p.omega[0] = s.w;
  std::vector<Wall> w;
  for (std::size_t k = 0; k < walls.size(); ++k)
    w.emplace_back("wall" + std::to_string(k), walls[k], 0);
  Solver  solver(st, std::move(p), std::move(w));
  Outcome out;
  bool    touched = false;
  long    free    = 0;
  for (long k = 0; k < 20000 && free < 200; ++k) {
    solver.step();
    const int nc     = int(solver.n_contacts());
    out.max_contacts = std::max(out.max_contacts, nc);
    touched          = touched || nc > 0;
    free             = touched && nc == 0 ? free + 1 : 0;
  }
  EXPECT_TRUE(touched && free >= 200) << "the sphere did not rebound";
  out.v = solver.particles().v[0];
  out.w = solver.particles().omega[0];
  return out;
}

/// The mesh run must reproduce the analytic run to 1e-10 of the velocity and spin scales, and
/// the impact must have been a real one (rebound, friction changed the spin).
void expect_same_rebound(const MeshGeometry& mesh, const std::vector<WallGeometry>& analytic,
                         const Shot& s, const std::string& what) {
  SCOPED_TRACE(what);
  const Outcome a = run({mesh}, s), b = run(analytic, s);
  const double  w_scale = kSpeed / kR;
  EXPECT_LE(norm(a.v - b.v), 1e-10 * kSpeed)
      << "mesh v " << a.v.x << " " << a.v.y << " " << a.v.z << ", analytic " << b.v.x << " "
      << b.v.y << " " << b.v.z;
  EXPECT_LE(norm(a.w - b.w), 1e-10 * w_scale);
  EXPECT_EQ(a.max_contacts, b.max_contacts);
  EXPECT_GT(norm(b.v - s.v), 0.5 * kSpeed); // it bounced
  if (norm(s.w) > 0) {
    EXPECT_GT(norm(b.w - s.w), 1e-3 * w_scale); // friction acted on the spin
  }
}

// ---- geometry -----------------------------------------------------------------------------------

/// Rigid placement used to tilt a flat test case into a general orientation.
struct Placement {
  Vec3               axis{0, 0, 1};
  double             angle = 0;
  Vec3               shift;
  [[nodiscard]] Vec3 point(const Vec3& p) const { return rotate(p, axis, angle) + shift; }
  [[nodiscard]] Vec3 dir(const Vec3& d) const { return rotate(d, axis, angle); }
  [[nodiscard]] Shot shot(const Shot& s) const { return {point(s.x), dir(s.v), dir(s.w)}; }
};

/// Square [-L, L]^2 at height z0, split along the diagonal (-L,-L)-(L,L).
MeshGeometry two_triangle_floor(double z0, double half) {
  return MeshGeometry({{-half, -half, z0}, {half, -half, z0}, {half, half, z0}, {-half, half, z0}},
                      {{0, 1, 2}, {0, 2, 3}});
}

/// Vertices of a fan of n triangles around `centre` (vertex 0) at height z0: an irregular ring.
std::vector<Vec3> fan_vertices(const Vec3& centre, int n) {
  std::vector<Vec3> v{centre};
  for (int k = 0; k < n; ++k) {
    const double a   = 2 * std::numbers::pi * k / n + 0.25 * std::sin(1.7 * k);
    const double rad = 12 * kR * (1 + 0.15 * std::cos(2.3 * k));
    v.push_back(centre + Vec3(rad * std::cos(a), rad * std::sin(a), 0));
  }
  return v;
}
Tris fan_triangles(int n) {
  Tris t;
  for (int k = 0; k < n; ++k)
    t.push_back({0, std::uint32_t(1 + k), std::uint32_t(1 + (k + 1) % n)});
  return t;
}

/// The 12 triangles of an axis-aligned box: the engine's own box triangulation, as a mesh.
MeshGeometry box_mesh(const Vec3& lo, const Vec3& hi) {
  std::vector<Vec3>                         pts;
  std::vector<std::array<std::uint32_t, 3>> tris;
  wall_surface(BoxGeometry{lo, hi}, pts, tris);
  return MeshGeometry(pts, tris);
}

/// Floor z = 0 (x in [0, 20 r]) and wall x = 0 (z in [0, 20 r]) sharing the crease y axis.
MeshGeometry crease_mesh() {
  const double a = 20 * kR, b = 10 * kR;
  return MeshGeometry({{0, -b, 0}, {0, b, 0}, {a, b, 0}, {a, -b, 0}, {0, b, a}, {0, -b, a}},
                      {{0, 3, 2}, {0, 2, 1}, {0, 1, 4}, {0, 4, 5}});
}

/// Contacts of g found by MeshGeometry::contacts, up to 16.
std::vector<WallContact> mesh_contacts(const MeshGeometry& g, const Vec3& c, double r) {
  std::vector<WallContact> out(16);
  out.resize(std::size_t(g.contacts(c, r, out.data(), 16)));
  return out;
}

void expect_same_contact(const WallContact& a, const WallContact& b, double r) {
  EXPECT_LE(norm(a.point - b.point), 1e-12 * r);
  EXPECT_LE(norm(a.normal - b.normal), 1e-12);
  EXPECT_NEAR(a.overlap, b.overlap, 1e-12 * r);
}

PlaneGeometry plane(const Vec3& point, const Vec3& normal) {
  return {point, normal, {}, {}, {}};
}

const Vec3 kTangential{0.04, -0.025, 0};
const Vec3 kSpin{150, 220, -90};

} // namespace

// ---- unit level: contact counts and values ------------------------------------------------------

TEST(MeshContacts, OneContactAboveEdgesAndVerticesOfFlatMesh) {
  const double        z0   = 0.3 * kR;
  const PlaneGeometry flat = plane({0, 0, z0}, {0, 0, 1});
  WallContact         ref[kMaxWallContacts];
  auto                check = [&](const MeshGeometry& g, const Vec3& xy, const std::string& what) {
    SCOPED_TRACE(what);
    for (double h : {0.95, 0.7, 0.2, 1e-3}) {
      const Vec3 c{xy.x, xy.y, z0 + h * kR};
      const auto got = mesh_contacts(g, c, kR);
      ASSERT_EQ(got.size(), 1u) << "height " << h;
      ASSERT_EQ(contacts(flat, c, kR, ref), 1);
      expect_same_contact(got[0], ref[0], kR);
    }
  };
  const MeshGeometry two = two_triangle_floor(z0, 10 * kR);
  check(two, {2 * kR, 2 * kR, 0}, "on the diagonal");
  check(two, {0, 0, 0}, "centre of the diagonal");
  check(two, {2 * kR + 1e-12 * kR, 2 * kR, 0}, "next to the diagonal");
  check(two, {3 * kR, -4 * kR, 0}, "face");

  const Vec3         centre{0.37 * kR, -0.21 * kR, z0};
  const auto         fv = fan_vertices(centre, 7);
  const MeshGeometry fan(fv, fan_triangles(7));
  check(fan, centre, "on the central vertex");
  check(fan, centre + Vec3(1e-11 * kR, -2e-11 * kR, 0), "next to the central vertex");
  for (int k = 1; k <= 7; ++k) {
    check(fan, centre + (fv[k] - centre) * 0.5, "on spoke " + std::to_string(k));
    check(fan, centre + (fv[k] - centre) * 0.1, "on spoke near the centre " + std::to_string(k));
  }
  // Dense sampling of the fan's interior.
  std::mt19937                           rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int                                    n = 0;
  while (n < 2000) {
    const Vec3 d{8 * kR * u(rng), 8 * kR * u(rng), 0};
    if (norm(d) > 8 * kR)
      continue;
    const Vec3 c   = centre + d + Vec3(0, 0, (0.5 + 0.45 * u(rng)) * kR);
    const auto got = mesh_contacts(fan, c, kR);
    ASSERT_EQ(got.size(), 1u) << "at " << d.x / kR << " " << d.y / kR;
    ASSERT_EQ(contacts(flat, c, kR, ref), 1);
    expect_same_contact(got[0], ref[0], kR);
    ++n;
  }
}

TEST(MeshContacts, NearEdgesAndVerticesAtEveryDistance) {
  // Centres at 1e-14 r ... 0.1 r from a shared edge or vertex of tilted flat meshes away from the
  // origin (a fan, and two triangles 2000 r large): there is no distance at which round-off
  // makes a second contact or tilts the normal; the contact is always the plane's.
  const Placement   place{normalized(Vec3(0.3, -1, 0.6)), 0.9, {0.05, -0.03, 0.02}};
  const Vec3        up = place.dir({0, 0, 1});
  const auto        fv = fan_vertices({0.37 * kR, -0.21 * kR, 0}, 7);
  std::vector<Vec3> placed;
  for (const auto& p : fv)
    placed.push_back(place.point(p));
  const MeshGeometry  fan(placed, fan_triangles(7));
  const double        big = 1000 * kR;
  const MeshGeometry  two({place.point({-big, -big, 0}), place.point({big, -big, 0}),
                           place.point({big, big, 0}), place.point({-big, big, 0})},
                          {{0, 1, 2}, {0, 2, 3}});
  const PlaneGeometry flat = plane(place.point({0, 0, 0}), up);
  struct Site {
    const MeshGeometry* mesh;
    Vec3                at;  ///< edge or vertex point, flat frame
    Vec3                dir; ///< in-plane direction of the offset
  };
  const std::vector<Site> sites{
      {&fan, fv[0], {1, 0, 0}},
      {&fan, fv[0], normalized(Vec3(-0.3, 0.8, 0))},
      {&fan, fv[0] + (fv[2] - fv[0]) * 0.5, normalized(cross(Vec3(0, 0, 1), fv[2] - fv[0]))},
      {&fan, fv[0] + (fv[2] - fv[0]) * 0.5, -normalized(cross(Vec3(0, 0, 1), fv[2] - fv[0]))},
      {&fan, fv[0] + (fv[5] - fv[0]) * 0.2, normalized(fv[5] - fv[0] + Vec3(0.1 * kR, 0, 0))},
      {&two, {3 * kR, 3 * kR, 0}, normalized(Vec3(1, -1, 0))},
      {&two, {3 * kR, 3 * kR, 0}, normalized(Vec3(-1, 1, 0))},
      {&two, {-200 * kR, -200 * kR, 0}, normalized(Vec3(1, -0.9, 0))},
  };
  WallContact ref[kMaxWallContacts];
  for (std::size_t k = 0; k < sites.size(); ++k)
    for (int e = -14; e <= -1; ++e)
      for (double h : {0.9, 0.5}) {
        const Vec3 c =
            place.point(sites[k].at + sites[k].dir * (std::pow(10.0, e) * kR)) + up * (h * kR);
        const auto got = mesh_contacts(*sites[k].mesh, c, kR);
        ASSERT_EQ(got.size(), 1u) << "site " << k << " offset 1e" << e << " r";
        ASSERT_EQ(contacts(flat, c, kR, ref), 1);
        EXPECT_LE(norm(got[0].normal - ref[0].normal), 1e-12) << "site " << k << " offset 1e" << e;
        EXPECT_NEAR(got[0].overlap, ref[0].overlap, 1e-11 * kR)
            << "site " << k << " offset 1e" << e;
      }
}

TEST(MeshContacts, NoContactOutOfReach) {
  const MeshGeometry two = two_triangle_floor(0, 10 * kR);
  EXPECT_TRUE(mesh_contacts(two, {0, 0, 1.0001 * kR}, kR).empty());
  EXPECT_TRUE(mesh_contacts(two, {11.5 * kR, 0, 0}, kR).empty());
  const MeshGeometry box = box_mesh({0, 0, 0}, {kR, kR, kR});
  EXPECT_TRUE(mesh_contacts(box, {2.01 * kR, 0.5 * kR, 0.5 * kR}, kR).empty());
  EXPECT_TRUE(mesh_contacts(box, {1.6 * kR, 1.6 * kR, 1.6 * kR}, kR).empty()); // corner diagonal
}

TEST(MeshContacts, FineMeshManyCandidatesOneContact) {
  // A sphere much larger than the triangles touches hundreds of them (more than any fixed
  // candidate buffer): still exactly the plane's contact. Diagonals alternate at random.
  const int         n = 60;
  const double      h = 0.1 * kR, z0 = -0.2 * kR;
  std::vector<Vec3> v;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      v.push_back({(i - n / 2) * h, (j - n / 2) * h, z0});
  Tris         t;
  std::mt19937 rng(3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const auto a = std::uint32_t(j * (n + 1) + i), b = a + 1, c = a + n + 1, d = c + 1;
      if (rng() & 1) {
        t.push_back({a, b, d});
        t.push_back({a, d, c});
      } else {
        t.push_back({a, b, c});
        t.push_back({b, d, c});
      }
    }
  const MeshGeometry  fine(v, t);
  const PlaneGeometry flat = plane({0, 0, z0}, {0, 0, 1});
  WallContact         ref[kMaxWallContacts];
  for (const Vec3 xy : {Vec3(0, 0, 0), Vec3(0.05 * kR, 0, 0), Vec3(0.1 * kR, 0.2 * kR, 0),
                        Vec3(0.0123 * kR, -0.456 * kR, 0), Vec3(-0.7 * kR, 0.35 * kR, 0)})
    for (double depth : {0.05, 0.3, 0.6}) {
      const Vec3 c{xy.x, xy.y, z0 + (1 - depth) * kR};
      const auto got = mesh_contacts(fine, c, kR);
      ASSERT_EQ(got.size(), 1u) << xy.x / kR << " " << xy.y / kR << " depth " << depth;
      ASSERT_EQ(contacts(flat, c, kR, ref), 1);
      expect_same_contact(got[0], ref[0], kR);
    }
}

TEST(MeshContacts, GridFindsWhatAllTrianglesFind) {
  // A wavy, non-convex surface of 7200 triangles, with several contacts in its valleys: the grid
  // query equals the query on a mesh made only of the triangles whose boxes meet the sphere's.
  const int         n = 60;
  const double      h = 0.25 * kR, amp = 0.4 * kR;
  std::vector<Vec3> v;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = (i - n / 2) * h, y = (j - n / 2) * h;
      v.push_back({x, y, amp * std::sin(x / (0.7 * kR)) * std::cos(y / (0.9 * kR))});
    }
  Tris t;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const auto a = std::uint32_t(j * (n + 1) + i), b = a + 1, c = a + n + 1, d = c + 1;
      t.push_back({a, b, d});
      t.push_back({a, d, c});
    }
  const MeshGeometry                     wavy(v, t);
  std::mt19937                           rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int                                    multi = 0;
  for (int s = 0; s < 300; ++s) {
    const double r = (0.4 + 0.5 * (u(rng) + 1)) * kR;
    const Vec3   c{5 * kR * u(rng), 5 * kR * u(rng), amp * u(rng) + 0.6 * r};
    Tris         near;
    for (const auto& tr : t) {
      bool away = false;
      for (int k = 0; k < 3 && !away; ++k) {
        const double lo = std::min({v[tr[0]][k], v[tr[1]][k], v[tr[2]][k]});
        const double hi = std::max({v[tr[0]][k], v[tr[1]][k], v[tr[2]][k]});
        away            = c[k] + r < lo || c[k] - r > hi;
      }
      if (!away)
        near.push_back(tr);
    }
    const auto got = mesh_contacts(wavy, c, r);
    if (near.empty()) {
      EXPECT_TRUE(got.empty());
      continue;
    }
    const auto want = mesh_contacts(MeshGeometry(v, near), c, r);
    ASSERT_EQ(got.size(), want.size()) << "sample " << s;
    for (const auto& g : got) {
      bool found = false;
      for (const auto& w : want)
        found = found ||
                (norm(g.point - w.point) < 1e-9 * r && std::abs(g.overlap - w.overlap) < 1e-9 * r);
      EXPECT_TRUE(found) << "sample " << s;
    }
    multi += got.size() > 1;
  }
  EXPECT_GT(multi, 0); // the valleys did produce multiple contacts
}

TEST(MeshContacts, BoxMeshEqualsBoxGeometry) {
  // Sphere centres all around a closed 12-triangle box, in face, edge and corner regions.
  const Vec3         lo{-3 * kR, -2 * kR, -1.5 * kR}, hi{3 * kR, 2 * kR, 1.5 * kR};
  const MeshGeometry mesh = box_mesh(lo, hi);
  const BoxGeometry  box{lo, hi};
  std::mt19937       rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  int                                    n = 0, corners = 0, edges = 0;
  while (n < 3000) {
    Vec3 c;
    for (int k = 0; k < 3; ++k)
      c[k] = lo[k] - kR + (hi[k] - lo[k] + 2 * kR) * u(rng);
    WallContact ref[kMaxWallContacts];
    int         outside = 0;
    for (int k = 0; k < 3; ++k)
      outside += c[k] < lo[k] || c[k] > hi[k];
    if (outside == 0 || contacts(box, c, kR, ref) == 0)
      continue;
    const auto got = mesh_contacts(mesh, c, kR);
    ASSERT_EQ(got.size(), 1u);
    expect_same_contact(got[0], ref[0], kR);
    corners += outside == 3;
    edges += outside == 2;
    ++n;
  }
  EXPECT_GT(corners, 50);
  EXPECT_GT(edges, 200);
  // Exactly on the face diagonals, edges and corners.
  for (const Vec3 c : {Vec3(0, 0, hi.z + 0.5 * kR), Vec3(hi.x + 0.3 * kR, 0, hi.z + 0.4 * kR),
                       Vec3(hi.x + 0.3 * kR, hi.y + 0.3 * kR, hi.z + 0.3 * kR),
                       Vec3(lo.x - 0.2 * kR, 0.5 * (lo.y + hi.y), 0.5 * (lo.z + hi.z))}) {
    WallContact ref[kMaxWallContacts];
    ASSERT_EQ(contacts(box, c, kR, ref), 1);
    const auto got = mesh_contacts(mesh, c, kR);
    ASSERT_EQ(got.size(), 1u);
    expect_same_contact(got[0], ref[0], kR);
  }
}

TEST(MeshContacts, ConcaveCreaseTwoContactsEachThePlanes) {
  const MeshGeometry  mesh  = crease_mesh();
  const PlaneGeometry floor = plane({0, 0, 0}, {0, 0, 1}), wall = plane({0, 0, 0}, {1, 0, 0});
  for (const Vec3 c : {Vec3(0.8 * kR, 0.3 * kR, 0.8 * kR), Vec3(0.95 * kR, -2 * kR, 0.5 * kR),
                       Vec3(0.3 * kR, 4.1 * kR, 0.9 * kR)}) {
    const auto got = mesh_contacts(mesh, c, kR);
    ASSERT_EQ(got.size(), 2u);
    WallContact f[kMaxWallContacts], w[kMaxWallContacts];
    ASSERT_EQ(contacts(floor, c, kR, f), 1);
    ASSERT_EQ(contacts(wall, c, kR, w), 1);
    const bool first_is_floor = got[0].normal.z > 0.5;
    expect_same_contact(got[first_is_floor ? 0 : 1], f[0], kR);
    expect_same_contact(got[first_is_floor ? 1 : 0], w[0], kR);
  }
  // Touching the floor only, next to the crease.
  const auto one = mesh_contacts(mesh, {1.2 * kR, 0, 0.9 * kR}, kR);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_NEAR(one[0].normal.z, 1, 1e-15);
}

// ---- verification: rebound in the solver --------------------------------------------------------

TEST(MeshWall, FlatFloorsReboundLikeThePlane) {
  struct Case {
    std::string                               name;
    MeshGeometry                              mesh;
    Placement                                 place;
    std::vector<std::pair<std::string, Vec3>> points; // impact points, in the flat frame
  };
  std::vector<Case> cases;
  const double      z0 = -0.4 * kR;
  cases.push_back({"two triangles",
                   two_triangle_floor(z0, 10 * kR),
                   {},
                   {{"face", {3 * kR, -4 * kR, z0}},
                    {"on the shared edge", {2 * kR, 2 * kR, z0}},
                    {"on the shared edge at its middle", {0, 0, z0}},
                    {"next to the shared edge", {2.02 * kR, 2 * kR, z0}},
                    {"just off the shared edge", {-1.5 * kR, -1.5 * kR + 1e-9 * kR, z0}}}});
  for (const Placement place :
       {Placement{}, Placement{normalized(Vec3(1, 2, 0.5)), 0.7, {1e-3, -2e-3, 5e-4}}}) {
    const Vec3        centre{0.37 * kR, -0.21 * kR, z0};
    const auto        fv = fan_vertices(centre, 7);
    std::vector<Vec3> placed;
    for (const auto& p : fv)
      placed.push_back(place.point(p));
    cases.push_back({place.angle == 0 ? "fan" : "tilted fan",
                     MeshGeometry(placed, fan_triangles(7)),
                     place,
                     {{"on the shared vertex", centre},
                      {"next to the shared vertex", centre + Vec3(0.013 * kR, -0.021 * kR, 0)},
                      {"on a shared edge", centre + (fv[3] - centre) * 0.45},
                      {"next to a shared edge",
                       centre + (fv[3] - centre) * 0.45 +
                           normalized(cross(Vec3(0, 0, 1), fv[3] - centre)) * (0.01 * kR)},
                      {"on another shared edge", centre + (fv[6] - centre) * 0.3},
                      {"face", (centre + fv[2] + fv[3]) / 3.0}}});
  }
  for (const auto& cs : cases) {
    const PlaneGeometry flat = plane(cs.place.point({0, 0, z0}), cs.place.dir({0, 0, 1}));
    for (const auto& [where, p] : cs.points) {
      const Vec3 up{0, 0, 1};
      expect_same_rebound(cs.mesh, {flat}, cs.place.shot(towards(p, up)),
                          cs.name + ", " + where + ", normal impact");
      expect_same_rebound(cs.mesh, {flat}, cs.place.shot(towards(p, up, kTangential, kSpin)),
                          cs.name + ", " + where + ", oblique and spinning");
      expect_same_rebound(cs.mesh, {flat},
                          cs.place.shot(towards(p, up, Vec3(-0.3, 0.2, 0), Vec3(0, 0, 400))),
                          cs.name + ", " + where + ", sliding fast");
    }
  }
}

TEST(MeshWall, BoxMeshReboundsLikeBoxGeometry) {
  const Vec3         shift{0.4 * kR, -0.3 * kR, 0.2 * kR};
  const Vec3         lo   = Vec3(-3 * kR, -2 * kR, -1.5 * kR) + shift;
  const Vec3         hi   = Vec3(3 * kR, 2 * kR, 1.5 * kR) + shift;
  const MeshGeometry mesh = box_mesh(lo, hi);
  const BoxGeometry  box{lo, hi};
  const Vec3         mid = (lo + hi) * 0.5;
  struct Impact {
    std::string name;
    Vec3        point, normal;
  };
  const std::vector<Impact> impacts{
      {"top face", {lo.x + 1.1 * kR, lo.y + 2.9 * kR, hi.z}, {0, 0, 1}},
      {"top face diagonal", {mid.x, mid.y, hi.z}, {0, 0, 1}},
      {"side face", {mid.x + 1.1 * kR, lo.y, mid.z + 0.3 * kR}, {0, -1, 0}},
      {"top edge, oblique", {hi.x, mid.y + 0.2 * kR, hi.z}, {1, 0, 1.3}},
      {"vertical edge, oblique", {hi.x, hi.y, mid.z + 0.1 * kR}, {1, 0.6, 0}},
      {"bottom edge, oblique", {mid.x - 0.7 * kR, lo.y, lo.z}, {0, -0.5, -1}},
      {"upper corner", hi, {1, 0.7, 1.2}},
      {"lower corner", {lo.x, hi.y, lo.z}, {-1.1, 0.8, -0.9}},
  };
  for (const auto& im : impacts) {
    const Vec3 n = normalized(im.normal);
    expect_same_rebound(mesh, {box}, towards(im.point, n), im.name + ", along the normal");
    const Vec3 vt = 0.04 * normalized(cross(n, Vec3(0.3, 1, 0.2)));
    expect_same_rebound(mesh, {box}, towards(im.point, n, vt, kSpin),
                        im.name + ", oblique and spinning");
  }
}

TEST(MeshWall, ConcaveCreaseTwoContactsLikeTwoPlanes) {
  const MeshGeometry      mesh  = crease_mesh();
  const PlaneGeometry     floor = plane({0, 0, 0}, {0, 0, 1}), wall = plane({0, 0, 0}, {1, 0, 0});
  const double            g = kR + kGap;
  const std::vector<Shot> shots{
      {{g, 0.3 * kR, g}, {-kSpeed, 0.03, -kSpeed}, {}},
      {{g, -1.1 * kR, g}, {-kSpeed, -0.02, -kSpeed}, kSpin},
      {{kR + 0.5 * kGap, 2 * kR, g}, {-0.8 * kSpeed, 0.05, -kSpeed}, {-300, 100, 50}},
  };
  for (std::size_t k = 0; k < shots.size(); ++k) {
    const Outcome a = run({mesh}, shots[k]), b = run({floor, wall}, shots[k]);
    EXPECT_EQ(a.max_contacts, 2) << "shot " << k;
    EXPECT_EQ(b.max_contacts, 2) << "shot " << k;
    expect_same_rebound(mesh, {floor, wall}, shots[k], "crease shot " + std::to_string(k));
  }
}
