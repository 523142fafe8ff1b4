# Role arbitration (gain tables, time-varying alpha, switching) is part of the room.
add_library(phrisim_controllers care.cc small_gemm.cc game.cc controllers.cc costs.cc gain_table.cc arbitration.cc
            human_estimator.cc estimated_policy.cc controller_check.cc)
target_include_directories(phrisim_controllers PUBLIC ${CMAKE_SOURCE_DIR}/src)
# SLICOT (Fortran) is linked directly; libslicot.so already depends on libgfortran, BLAS and
# LAPACK, but a static SLICOT would not, so name them explicitly.
target_link_libraries(phrisim_controllers
  PUBLIC phrisim_common Eigen3::Eigen
  PRIVATE ${SLICOT_LIBRARY} PkgConfig::LAPACKE LAPACK::LAPACK gfortran)
# Li et al. 2019's sharing rule (controller.sharing).
target_sources(phrisim_controllers PRIVATE sharing.cc)
phrisim_warnings(phrisim_controllers)
