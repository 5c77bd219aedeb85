# bridge: lattice <-> continuum (Cauchy-Born constants, wave speeds, strength, stable step,
# four-condition calibration). Uses pm's force-law and lattice types.
# Two layers: `bridge` is the physics (needs only pm_core's force law, lattice and shapes);
# `bridge_case` is case-file handling and the CLI (needs pm_case).
add_library(bridge
  bond_properties.cpp
  bond_tangent.cpp
  calibration.cpp
  cauchy_born.cpp
  elastic_constants.cpp
  finite_specimen.cpp
  forward_report.cpp
  fracture_energy.cpp
  lattice_bonds.cpp
  lattice_material.cpp
  md_mapping.cpp
  mixture.cpp
  network_elasticity.cpp
  stable_step.cpp
  strength.cpp
  sweep.cpp
  wave_speeds.cpp
)
add_library(pmfrag::bridge ALIAS bridge)
target_include_directories(bridge PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(bridge PUBLIC pmfrag::pm_core Eigen3::Eigen PRIVATE pmfrag_options)
add_library(bridge_case bridge_cli.cpp case_targets.cpp)
add_library(pmfrag::bridge_case ALIAS bridge_case)
target_link_libraries(bridge_case PUBLIC bridge pmfrag::pm_case PRIVATE pmfrag_options)
# GCC 12 reports a false -Wmaybe-uninitialized inside its own AVX-512 intrinsics when Eigen's
# GEMM kernels are inlined with -march=native (GCC bug 105593, fixed in GCC 13). Silence only
# that warning, only on the affected compilers, for the bridge and its tests.
set(PMFRAG_EIGEN_AVX512_WORKAROUND
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-maybe-uninitialized>
  CACHE INTERNAL "")
target_compile_options(bridge PRIVATE ${PMFRAG_EIGEN_AVX512_WORKAROUND})
target_compile_options(bridge_case PRIVATE ${PMFRAG_EIGEN_AVX512_WORKAROUND})
