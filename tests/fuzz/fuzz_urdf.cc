// Fuzz target: the URDF chain loader (urdfdom underneath). Errors must be InputErrors; a chain
// that loads has finite, non-negative masses (0: a link without <inertial>) and finite link
// poses at q = 0.
#include <cmath>
#include <vector>

#include "fuzz_common.h"
#include "sim/mujoco/ur5_urdf.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  PHRISIM_FUZZ_GUARD("fuzz_urdf", {
    const phrisim::UrdfChain chain = phrisim::parse_urdf_chain(xml, "fuzz.urdf");
    const std::vector<double> q(static_cast<size_t>(chain.revolute_count()), 0.0);
    for (size_t i = 0; i < chain.links.size(); ++i) {
      if (!(chain.links[i].mass >= 0) || !std::isfinite(chain.links[i].mass))
        phrisim_fuzz::property_failed("fuzz_urdf", "a link with a bad mass was accepted");
      if (!chain.link_pose(q, i).matrix().allFinite())
        phrisim_fuzz::property_failed("fuzz_urdf", "non-finite link pose");
    }
  })
  return 0;
}
