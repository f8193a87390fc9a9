// The substrate link of a build without deal.II: no scene can have a substrate (load_scene refuses
// it), so every run gets the do-nothing link.
#include "app/substrate/substrate_link.hpp"

#include "base/error.hpp"

namespace pulvis::app {

std::unique_ptr<SubstrateLink> make_substrate_link(const Scene& /*scene*/,
                                                   dem::Solver& /*solver*/) {
  return std::make_unique<SubstrateLink>();
}

bool is_writing_rank() {
  return true;
}

void run_substrate_alone(const Scene& /*scene*/, const std::filesystem::path& /*out_dir*/) {
  throw InputError("this build of pulvis has no substrate model (deal.II was not found when it "
                   "was built; ./setup.sh installs it)");
}

} // namespace pulvis::app
