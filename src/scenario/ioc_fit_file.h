// The IOC fit file of interface.md, written by `phrisim ioc` and read for human.model: ioc.
// It lives with the scenario loader's YAML stack, so the human room links no YAML library.
#pragma once
#include <filesystem>
#include <string>

#include "human_models/human_spec.h"
#include "human_models/ioc.h"

namespace phrisim {

// The fit file ("ioc:" with game, gain, setpoint, weights, gain_residual, weight_residual,
// samples; plus alpha, std_errors and diagnostics), numbers in shortest round-trip form.
std::string ioc_fit_to_yaml(const IocFit& fit);
// Reads a fit file; `weights` is required, the rest optional. Throws InputError at
// FILE:LINE:COL for bad YAML, unknown or duplicate keys, bad sizes, Qhh not symmetric PSD or
// Rh not symmetric positive definite.
IocFit read_ioc_fit(const std::filesystem::path& path);
// The fitted weights of a fit file, for the Human (read_ioc_fit's Qhh, Rh and source).
FittedWeights read_fitted_weights(const std::filesystem::path& path);

}  // namespace phrisim
