// Fuzz target: the IOC fit-file reader (read_ioc_fit). Errors must be InputErrors; a file that
// reads has finite weights of matching sizes.
#include "fuzz_common.h"
#include "scenario/ioc_fit_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto path = phrisim_fuzz::write_scratch("fit.yaml", text);
  PHRISIM_FUZZ_GUARD("fuzz_ioc_fit", {
    const phrisim::IocFit fit = phrisim::read_ioc_fit(path);
    if (!fit.Qhh.allFinite() || !fit.Rh.allFinite() || fit.Qhh.rows() != 2 * fit.Rh.rows())
      phrisim_fuzz::property_failed("fuzz_ioc_fit", "fit file read with bad weights");
  })
  return 0;
}
