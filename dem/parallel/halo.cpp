#include "dem/parallel/halo.hpp"

#include "dem/particles/reorder.hpp"

#include "base/error.hpp"
#include "base/stopwatch.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace pulvis::dem {

namespace {
constexpr int kTag = 7301; // the halo's messages (on its own communicator)
} // namespace

std::vector<char> Halo::all_to_all(const std::vector<Parcel>& out, std::vector<int>& rcount,
                                   std::vector<int>& rdisp) const {
  const Stopwatch watch(comm_seconds_);
  // One all-to-all of the byte counts, one of the bytes.
  std::vector<int> scount(usize()), sdisp(usize());
  rcount.assign(usize(), 0);
  rdisp.assign(usize(), 0);
  for (std::size_t r = 0; r < usize(); ++r)
    scount[r] = int(out[r].bytes.size());
  MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, comm_);
  int s_total = 0, r_total = 0;
  for (std::size_t r = 0; r < usize(); ++r) {
    sdisp[r] = s_total;
    rdisp[r] = r_total;
    s_total += scount[r];
    r_total += rcount[r];
  }
  std::vector<char> sbuf, rbuf;
  sbuf.reserve(std::size_t(s_total));
  rbuf.resize(std::size_t(r_total));
  for (const auto& o : out)
    sbuf.insert(sbuf.end(), o.bytes.begin(), o.bytes.end());
  MPI_Alltoallv(sbuf.data(), scount.data(), sdisp.data(), MPI_CHAR, rbuf.data(), rcount.data(),
                rdisp.data(), MPI_CHAR, comm_);
  return rbuf;
}

Halo::Halo(MPI_Comm comm, const Domain& domain) : domain_(domain) {
  MPI_Comm_dup(comm, &comm_);
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  slabs_ = Slabs::uniform(size_, domain.lower.x, domain.upper.x);
  lists_.send_index.resize(usize());
  lists_.send_shift.resize(usize());
  lists_.recv_first.assign(usize(), 0);
  lists_.recv_count.assign(usize(), 0);
  send_buf_.resize(usize());
  recv_buf_.resize(usize());
}

std::size_t Halo::CopyLists::bytes() const {
  std::size_t b = (recv_first.capacity() + recv_count.capacity()) * sizeof(int);
  for (const auto& i : send_index)
    b += i.capacity() * sizeof(std::uint32_t);
  for (const auto& s : send_shift)
    b += s.capacity() * sizeof(Vec3);
  return b;
}

std::size_t Halo::keep_lists() {
  kept_.push_back(lists_);
  return kept_.size() - 1;
}

void Halo::use_kept_lists(std::size_t handle) {
  PULVIS_CHECK(handle < kept_.size(), "halo: no kept copy lists {} ({} kept)", handle,
               kept_.size());
  lists_ = kept_[handle];
}

std::size_t Halo::kept_bytes() const {
  std::size_t b = kept_.capacity() * sizeof(CopyLists);
  for (const auto& k : kept_)
    b += k.bytes();
  return b;
}

Halo::~Halo() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized && comm_ != MPI_COMM_NULL)
    MPI_Comm_free(&comm_);
}

Domain Halo::local_domain() const {
  Domain d      = domain_;
  d.periodic[0] = false; // across ranks: halo copies with the box's shift
  return d;
}

void Halo::balance(const ParticleStore& p, bool every_rank_has_all, std::span<const double> owner_x,
                   std::span<const std::uint32_t> load) {
  // 1024 bins per rank: a bound lands within 1/1024 of a mean slab of its quantile.
  const double           lo = domain_.lower.x, hi = domain_.upper.x;
  const int              bins = 1024 * size_;
  std::vector<long long> counts(std::size_t(bins), 0);
  const double           scale = bins / (hi - lo);
  for (std::size_t i = 0; i < p.n_local; ++i) {
    const double x = owner_x.empty() ? p.x[i].x : owner_x[i];
    counts[std::size_t(std::clamp(int((x - lo) * scale), 0, bins - 1))] +=
        load.empty() ? 1 : load[i];
  }
  if (!every_rank_has_all)
    MPI_Allreduce(MPI_IN_PLACE, counts.data(), bins, MPI_LONG_LONG, MPI_SUM, comm_);
  slabs_ = Slabs::balanced(size_, lo, hi, counts);
  ++rebalanced_;
}

void Halo::distribute(ParticleStore& p) {
  p.remove_if(others_of_all(p));
}

std::vector<char> Halo::others_of_all(ParticleStore& p, std::span<const double> owner_x) {
  PULVIS_ASSERT(p.n_ghost() == 0, "others_of_all() before any ghost");
  for (std::size_t i = 0; i < p.n_local; ++i)
    p.x[i] = domain_.wrap(p.x[i]);
  balance(p, true, owner_x);
  std::vector<char> other(p.n_local, 0);
  for (std::size_t i = 0; i < p.n_local; ++i)
    other[i] = slabs_.owner(owner_x.empty() ? p.x[i].x : owner_x[i]) != rank_;
  return other;
}

void Halo::rebalance(const ParticleStore& p, std::span<const double> owner_x,
                     std::span<const std::uint32_t> load) {
  const Stopwatch watch(comm_seconds_);
  long long       mine[2] = {(long long)p.n_local, 0}; // particles, load
  if (load.empty())
    mine[1] = mine[0];
  else
    for (std::size_t i = 0; i < p.n_local; ++i)
      mine[1] += load[i];
  std::vector<long long> all(2 * usize());
  MPI_Allgather(mine, 2, MPI_LONG_LONG, all.data(), 2, MPI_LONG_LONG, comm_);
  long long particles = 0, total = 0, most = 0;
  for (std::size_t r = 0; r < usize(); ++r)
    particles += all[2 * r], total += all[2 * r + 1], most = std::max(most, all[2 * r + 1]);
  // Every rank sees the same loads, so all decide alike: rebalance beyond 2 % above the mean,
  // and by more than 8 particles' worth.
  const double mean = double(total) / size_;
  const double unit = double(total) / double(std::max(1LL, particles));
  if (double(most) > 1.02 * mean && double(most) - mean > 8 * unit)
    balance(p, false, owner_x, load);
}

void Halo::migrate(ParticleStore& p, std::vector<Wall>& walls, NeighborList& list,
                   const std::vector<char>& remove, std::span<const double> owner_x) {
  PULVIS_ASSERT(p.n_ghost() == 0, "migrate() needs the ghosts dropped");
  const std::size_t           n    = p.n_local;
  std::vector<char>           gone = remove.empty() ? std::vector<char>(n, 0) : remove;
  std::vector<Parcel>         out(usize());
  std::vector<CarriedHistory> carried;
  for (std::size_t i = 0; i < n; ++i) {
    if (gone[i])
      continue;
    p.x[i]      = domain_.wrap(p.x[i]);
    const int r = slabs_.owner(owner_x.empty() ? p.x[i].x : owner_x[i]);
    if (r == rank_)
      continue;
    gone[i]   = 1;
    Parcel& o = out[std::size_t(r)];
    p.owned_to_parcel(i, o);
    for (const auto& w : walls)
      o.put(w.particle_state(i));
    carried.clear();
    list.carried_histories(p.id[i], carried);
    o.put(std::uint32_t(carried.size()));
    for (const auto& c : carried)
      o.put(c);
  }

  std::vector<int>        rcount, rdisp;
  const std::vector<char> rbuf = all_to_all(out, rcount, rdisp);

  // Drop what left (walls keep the rest's data, in order), then append what came.
  if (std::find(gone.begin(), gone.end(), char(1)) != gone.end()) {
    std::vector<std::uint32_t> kept;
    kept.reserve(n);
    for (std::uint32_t i = 0; i < n; ++i)
      if (!gone[i])
        kept.push_back(i);
    p.remove_if(gone);
    for (auto& w : walls)
      w.reorder(kept);
  }
  const std::size_t              first = p.n_local;
  std::vector<WallParticleState> states;
  std::vector<CarriedHistory>    arrived;
  ParcelReader                   in(rbuf);
  while (!in.done()) {
    p.owned_from_parcel(in);
    for (std::size_t k = 0; k < walls.size(); ++k)
      states.push_back(in.take<WallParticleState>());
    const auto m = in.take<std::uint32_t>();
    for (std::uint32_t k = 0; k < m; ++k)
      arrived.push_back(in.take<CarriedHistory>());
  }
  for (std::size_t k = 0; k < walls.size(); ++k) {
    walls[k].resize(p.n_local);
    for (std::size_t i = first; i < p.n_local; ++i)
      walls[k].set_particle_state(i, states[(i - first) * walls.size() + k]);
  }
  list.add_carried_histories(arrived);
}

void Halo::exchange_ghosts(ParticleStore& p, double cut) {
  const double lo = domain_.lower.x, hi = domain_.upper.x;
  const bool   px = domain_.periodic[0];
  const double L  = px ? hi - lo : 0.0;
  for (int r = 0; r < size_; ++r) {
    lists_.send_index[std::size_t(r)].clear();
    lists_.send_shift[std::size_t(r)].clear();
  }
  const std::array<double, 3> shifts{0.0, -L, L};
  const int                   n_shifts = px ? 3 : 1;
  for (std::uint32_t i = 0; i < p.n_local; ++i) {
    const double x = p.x[i].x;
    for (int k = 0; k < n_shifts; ++k) {
      const double s = shifts[std::size_t(k)], xs = x + s;
      if (px && (xs + cut < lo || xs - cut >= hi))
        continue; // the image is nowhere near the box
      const int r0 = slabs_.owner(xs - cut), r1 = slabs_.owner(xs + cut);
      for (int r = r0; r <= r1; ++r) {
        if (r == rank_ && s == 0)
          continue;
        const auto [u, w] =
            px ? slabs_.clipped(r, lo, hi)
               : std::pair{slabs_.bound[std::size_t(r)], slabs_.bound[std::size_t(r) + 1]};
        if (!(u < w))
          continue; // an empty slab
        const double gap = xs < u ? u - xs : (xs >= w ? xs - w : 0.0);
        if (gap < cut) {
          lists_.send_index[std::size_t(r)].push_back(i);
          lists_.send_shift[std::size_t(r)].push_back(Vec3{s, 0, 0});
        }
      }
    }
  }
  std::vector<Parcel> out(usize());
  for (int r = 0; r < size_; ++r)
    for (std::size_t k = 0; k < lists_.send_index[std::size_t(r)].size(); ++k)
      p.ghost_to_parcel(lists_.send_index[std::size_t(r)][k], lists_.send_shift[std::size_t(r)][k],
                        out[std::size_t(r)]);
  std::vector<int>        rcount, rdisp;
  const std::vector<char> rbuf = all_to_all(out, rcount, rdisp);
  for (int r = 0; r < size_; ++r) {
    lists_.recv_first[std::size_t(r)] = int(p.n_remote);
    ParcelReader in(std::span<const char>(rbuf).subspan(std::size_t(rdisp[std::size_t(r)]),
                                                        std::size_t(rcount[std::size_t(r)])));
    while (!in.done())
      p.ghost_from_parcel(in);
    lists_.recv_count[std::size_t(r)] = int(p.n_remote) - lists_.recv_first[std::size_t(r)];
  }
}

template <class Pack, class Unpack> void Halo::forward(int width, Pack&& pack, Unpack&& unpack) {
  const Stopwatch watch(comm_seconds_);
  requests_.clear();
  for (int r = 0; r < size_; ++r) {
    const auto ru = std::size_t(r);
    if (lists_.recv_count[ru] > 0) {
      recv_buf_[ru].resize(std::size_t(lists_.recv_count[ru]) * std::size_t(width));
      MPI_Irecv(recv_buf_[ru].data(), int(recv_buf_[ru].size()), MPI_DOUBLE, r, kTag, comm_,
                &requests_.emplace_back());
    }
  }
  for (int r = 0; r < size_; ++r) {
    const auto  ru  = std::size_t(r);
    const auto& idx = lists_.send_index[ru];
    if (idx.empty())
      continue;
    auto& buf = send_buf_[ru];
    buf.resize(idx.size() * std::size_t(width));
    for (std::size_t k = 0; k < idx.size(); ++k)
      pack(idx[k], lists_.send_shift[ru][k], buf.data() + k * std::size_t(width));
    MPI_Isend(buf.data(), int(buf.size()), MPI_DOUBLE, r, kTag, comm_, &requests_.emplace_back());
  }
  MPI_Waitall(int(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
  for (int r = 0; r < size_; ++r) {
    const auto ru = std::size_t(r);
    for (int k = 0; k < lists_.recv_count[ru]; ++k)
      unpack(std::size_t(lists_.recv_first[ru] + k),
             recv_buf_[ru].data() + std::size_t(k) * std::size_t(width));
  }
}

template <class Pack, class Unpack> void Halo::reverse(int width, Pack&& pack, Unpack&& unpack) {
  const Stopwatch watch(comm_seconds_);
  requests_.clear();
  for (int r = 0; r < size_; ++r) {
    const auto ru = std::size_t(r);
    if (!lists_.send_index[ru].empty()) {
      recv_buf_[ru].resize(lists_.send_index[ru].size() * std::size_t(width));
      MPI_Irecv(recv_buf_[ru].data(), int(recv_buf_[ru].size()), MPI_DOUBLE, r, kTag + 1, comm_,
                &requests_.emplace_back());
    }
  }
  for (int r = 0; r < size_; ++r) {
    const auto ru = std::size_t(r);
    if (lists_.recv_count[ru] == 0)
      continue;
    auto& buf = send_buf_[ru];
    buf.resize(std::size_t(lists_.recv_count[ru]) * std::size_t(width));
    for (int k = 0; k < lists_.recv_count[ru]; ++k)
      pack(std::size_t(lists_.recv_first[ru] + k),
           buf.data() + std::size_t(k) * std::size_t(width));
    MPI_Isend(buf.data(), int(buf.size()), MPI_DOUBLE, r, kTag + 1, comm_,
              &requests_.emplace_back());
  }
  MPI_Waitall(int(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
  for (int r = 0; r < size_; ++r) {
    const auto  ru  = std::size_t(r);
    const auto& idx = lists_.send_index[ru];
    for (std::size_t k = 0; k < idx.size(); ++k)
      unpack(idx[k], recv_buf_[ru].data() + k * std::size_t(width));
  }
}

void Halo::refresh(ParticleStore& p) {
  const bool        heat = p.has_heat();
  const std::size_t base = p.n_local;
  forward(
      heat ? 10 : 9,
      [&](std::uint32_t i, const Vec3& shift, double* d) {
        const Vec3 x = p.x[i] + shift;
        d[0] = x.x, d[1] = x.y, d[2] = x.z;
        d[3] = p.v[i].x, d[4] = p.v[i].y, d[5] = p.v[i].z;
        d[6] = p.omega[i].x, d[7] = p.omega[i].y, d[8] = p.omega[i].z;
        if (heat)
          d[9] = p.temperature[i];
      },
      [&](std::size_t k, const double* d) {
        const std::size_t g = base + k;
        p.x[g]              = {d[0], d[1], d[2]};
        p.v[g]              = {d[3], d[4], d[5]};
        p.omega[g]          = {d[6], d[7], d[8]};
        if (heat)
          p.temperature[g] = d[9];
      });
}

void Halo::fold_forces(ParticleStore& p, double* rate, double* conductance) {
  const std::size_t base  = p.n_local;
  const int         width = 6 + (rate ? 1 : 0) + (conductance ? 1 : 0);
  reverse(
      width,
      [&](std::size_t k, double* d) {
        const std::size_t g = base + k;
        d[0] = p.force[g].x, d[1] = p.force[g].y, d[2] = p.force[g].z;
        d[3] = p.torque[g].x, d[4] = p.torque[g].y, d[5] = p.torque[g].z;
        p.force[g] = {}, p.torque[g] = {};
        if (rate) {
          d[6] = rate[g], rate[g] = 0;
          if (conductance)
            d[7] = conductance[g], conductance[g] = 0;
        }
      },
      [&](std::uint32_t i, const double* d) {
        p.force[i] += Vec3{d[0], d[1], d[2]};
        p.torque[i] += Vec3{d[3], d[4], d[5]};
        if (rate) {
          rate[i] += d[6];
          if (conductance)
            conductance[i] += d[7];
        }
      });
}

void Halo::fold_heat(const ParticleStore& p, double* rate, double* conductance) {
  const std::size_t base = p.n_local;
  reverse(
      conductance ? 2 : 1,
      [&](std::size_t k, double* d) {
        d[0]           = rate[base + k];
        rate[base + k] = 0;
        if (conductance) {
          d[1]                  = conductance[base + k];
          conductance[base + k] = 0;
        }
      },
      [&](std::uint32_t i, const double* d) {
        rate[i] += d[0];
        if (conductance)
          conductance[i] += d[1];
      });
}

void Halo::refresh_temperatures(ParticleStore& p) {
  const std::size_t base = p.n_local;
  forward(
      1, [&](std::uint32_t i, const Vec3&, double* d) { d[0] = p.temperature[i]; },
      [&](std::size_t k, const double* d) { p.temperature[base + k] = d[0]; });
}

ParticleStore Halo::gather(const ParticleStore& p, int root) const {
  Parcel mine;
  for (std::size_t i = 0; i < p.n_local; ++i)
    p.owned_to_parcel(i, mine);
  int              bytes = int(mine.bytes.size());
  std::vector<int> count(usize()), disp(usize());
  MPI_Gather(&bytes, 1, MPI_INT, count.data(), 1, MPI_INT, root, comm_);
  int total = 0;
  for (std::size_t r = 0; r < usize(); ++r)
    disp[r] = total, total += count[r];
  std::vector<char> all(rank_ == root ? std::size_t(total) : 0);
  MPI_Gatherv(mine.bytes.data(), bytes, MPI_CHAR, all.data(), count.data(), disp.data(), MPI_CHAR,
              root, comm_);
  ParticleStore out;
  out.with_heat   = p.has_heat();
  out.with_clumps = p.has_clumps();
  if (rank_ != root)
    return out;
  ParcelReader in(all);
  while (!in.done())
    out.owned_from_parcel(in);
  out.permute(ascending_order(out.id, out.n_local));
  return out;
}

std::vector<double> Halo::all_gather(std::span<const double> values) const {
  const Stopwatch  watch(comm_seconds_);
  int              n = int(values.size());
  std::vector<int> count(usize()), disp(usize());
  MPI_Allgather(&n, 1, MPI_INT, count.data(), 1, MPI_INT, comm_);
  int total = 0;
  for (std::size_t r = 0; r < usize(); ++r)
    disp[r] = total, total += count[r];
  std::vector<double> all(static_cast<std::size_t>(total));
  MPI_Allgatherv(values.data(), n, MPI_DOUBLE, all.data(), count.data(), disp.data(), MPI_DOUBLE,
                 comm_);
  return all;
}

std::vector<double> Halo::all_gather_equal(std::span<const double> values) const {
  const Stopwatch     watch(comm_seconds_);
  std::vector<double> all(values.size() * usize());
  MPI_Allgather(values.data(), int(values.size()), MPI_DOUBLE, all.data(), int(values.size()),
                MPI_DOUBLE, comm_);
  return all;
}

std::vector<std::vector<std::uint8_t>> Halo::gather_bytes(const std::vector<std::uint8_t>& bytes,
                                                          int root) const {
  const Stopwatch  watch(comm_seconds_);
  int              n = int(bytes.size());
  std::vector<int> count(usize()), disp(usize());
  MPI_Gather(&n, 1, MPI_INT, count.data(), 1, MPI_INT, root, comm_);
  int total = 0;
  for (std::size_t r = 0; r < usize(); ++r)
    disp[r] = total, total += count[r];
  std::vector<std::uint8_t> all(rank_ == root ? std::size_t(total) : 0);
  MPI_Gatherv(bytes.data(), n, MPI_BYTE, all.data(), count.data(), disp.data(), MPI_BYTE, root,
              comm_);
  std::vector<std::vector<std::uint8_t>> parts;
  if (rank_ == root)
    for (std::size_t r = 0; r < usize(); ++r)
      parts.emplace_back(all.begin() + disp[r], all.begin() + disp[r] + count[r]);
  return parts;
}

void Halo::write_checkpoint(ArchiveWriter& out, const std::string& prefix) const {
  out.put(prefix + "/slabs", std::span<const double>(slabs_.bound));
  std::vector<std::int64_t> recv;
  for (std::size_t r = 0; r < usize(); ++r) {
    out.put(fmt::format("{}/send/{}/index", prefix, r),
            std::span<const std::uint32_t>(lists_.send_index[r]));
    out.put(fmt::format("{}/send/{}/shift", prefix, r),
            std::span<const Vec3>(lists_.send_shift[r]));
    recv.push_back(lists_.recv_first[r]);
    recv.push_back(lists_.recv_count[r]);
  }
  out.put(prefix + "/recv", std::span<const std::int64_t>(recv));
  out.put(prefix + "/counters", std::vector<std::int64_t>{std::int64_t(rebalanced_)});
}

void Halo::read_checkpoint(const ArchiveReader& in, const std::string& prefix) {
  in.get(prefix + "/slabs", slabs_.bound);
  in.require(slabs_.bound.size() == usize() + 1, "the slabs are not one per rank");
  const auto recv = in.int64s(prefix + "/recv");
  in.require(recv.size() == 2 * usize(), "the halo's receive lists are not one per rank");
  for (std::size_t r = 0; r < usize(); ++r) {
    in.get(fmt::format("{}/send/{}/index", prefix, r), lists_.send_index[r]);
    in.get(fmt::format("{}/send/{}/shift", prefix, r), lists_.send_shift[r]);
    in.require(lists_.send_index[r].size() == lists_.send_shift[r].size(),
               "a send list without its shifts");
    lists_.recv_first[r] = int(recv[2 * r]);
    lists_.recv_count[r] = int(recv[2 * r + 1]);
  }
  const auto c = in.int64s(prefix + "/counters");
  in.require(c.size() == 1, "the halo's counters");
  rebalanced_ = std::size_t(c[0]);
}

bool Halo::any(bool local) const {
  const Stopwatch watch(comm_seconds_);
  int             in = local ? 1 : 0, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, comm_);
  return out != 0;
}

double Halo::max(double local) const {
  if (!carry_.empty()) { // one all-gather for the maximum and the carried values
    std::vector<double> mine{local};
    mine.insert(mine.end(), carry_.begin(), carry_.end());
    carry_.clear();
    const std::size_t         width = mine.size();
    const std::vector<double> all   = all_gather_equal(mine);
    carried_.clear();
    double most = -INFINITY;
    for (std::size_t k = 0; k < all.size(); k += width) {
      most = std::max(most, all[k]);
      carried_.insert(carried_.end(), all.begin() + long(k) + 1, all.begin() + long(k + width));
    }
    return most;
  }
  const Stopwatch watch(comm_seconds_);
  double          out = 0;
  MPI_Allreduce(&local, &out, 1, MPI_DOUBLE, MPI_MAX, comm_);
  return out;
}

void Halo::carry(std::span<const double> values) {
  carry_.assign(values.begin(), values.end());
  carried_.clear();
}

void Halo::max(std::span<double> values) const {
  const Stopwatch watch(comm_seconds_);
  MPI_Allreduce(MPI_IN_PLACE, values.data(), int(values.size()), MPI_DOUBLE, MPI_MAX, comm_);
}

double Halo::sum(double local) const {
  const Stopwatch watch(comm_seconds_);
  double          out = 0;
  MPI_Allreduce(&local, &out, 1, MPI_DOUBLE, MPI_SUM, comm_);
  return out;
}

long long Halo::sum(long long local) const {
  const Stopwatch watch(comm_seconds_);
  long long       out = 0;
  MPI_Allreduce(&local, &out, 1, MPI_LONG_LONG, MPI_SUM, comm_);
  return out;
}

void Halo::sum(std::span<double> values) const {
  const Stopwatch watch(comm_seconds_);
  MPI_Allreduce(MPI_IN_PLACE, values.data(), int(values.size()), MPI_DOUBLE, MPI_SUM, comm_);
}

void Halo::check(const std::string& error) const {
  int mine = error.empty() ? size_ : rank_, first = size_;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm_);
  if (first == size_)
    return;
  int length = int(error.size());
  MPI_Bcast(&length, 1, MPI_INT, first, comm_);
  std::string message = error;
  message.resize(std::size_t(length));
  MPI_Bcast(message.data(), length, MPI_CHAR, first, comm_);
  throw RunError(message);
}

} // namespace pulvis::dem
