// Fuzz target: the IOC CSV reader (read_ioc_csv) and, for data it accepts, the fit itself on a
// fixed 1-DOF CGT game: bad data end in InputError, an inadmissible fit in RunError, and a fit
// that succeeds has finite numbers.
#include "controllers/game.h"
#include "fuzz_common.h"
#include "human_models/ioc.h"
#include "io/ioc_csv.h"

namespace {

const phrisim::Game& fixed_game() {
  static const phrisim::Game game = [] {
    phrisim::Plant plant;
    plant.M = phrisim::Mat::Constant(1, 1, 10.0);
    plant.D = phrisim::Mat::Constant(1, 1, 25.0);
    plant.K = phrisim::Mat::Zero(1, 1);
    phrisim::Weights w;
    w.Qhh = Eigen::Vector2d(1, 1e-4).asDiagonal();
    w.Qrr = Eigen::Vector2d(1, 1e-4).asDiagonal();
    w.Qhr = phrisim::Mat::Zero(2, 2);
    w.Qrh = phrisim::Mat::Zero(2, 2);
    w.Rh = phrisim::Mat::Constant(1, 1, 5e-4);
    w.Rr = phrisim::Mat::Constant(1, 1, 5e-4);
    return phrisim::make_game(plant, w, Eigen::Vector2d(1, 0), Eigen::Vector2d(0.5, 0));
  }();
  return game;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto path = phrisim_fuzz::write_scratch("data.csv", text);
  PHRISIM_FUZZ_GUARD("fuzz_ioc_csv", {
    const phrisim::IocData d = phrisim::read_ioc_csv(path);
    if (d.dof == 1) {
      const phrisim::IocFit fit =
          phrisim::fit_ioc(d, fixed_game(), phrisim::ControllerType::cgt, 0.5);
      if (!fit.gain.allFinite() || !fit.Qhh.allFinite() || !fit.Rh.allFinite())
        phrisim_fuzz::property_failed("fuzz_ioc_csv", "fit succeeded with non-finite numbers");
    }
  })
  return 0;
}
