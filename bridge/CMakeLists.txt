# bridge: lattice <-> continuum (Cauchy-Born constants, wave speeds, strength, stable step,
# four-condition calibration). Uses pm's force-law and lattice types.
add_library(bridge
  bond_properties.cpp
  bridge_cli.cpp
  calibration.cpp
  case_targets.cpp
  cauchy_born.cpp
  elastic_constants.cpp
  finite_specimen.cpp
  forward_report.cpp
  fracture_energy.cpp
  lattice_bonds.cpp
  lattice_material.cpp
  md_mapping.cpp
  mixture.cpp
  stable_step.cpp
  strength.cpp
  sweep.cpp
  wave_speeds.cpp
)
add_library(pmfrag::bridge ALIAS bridge)
target_include_directories(bridge PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(bridge PUBLIC pmfrag::pm Eigen3::Eigen PRIVATE pmfrag_options)
# GCC 12 reports a false -Wmaybe-uninitialized inside its own AVX-512 intrinsics when Eigen's
# GEMM kernels are inlined with -march=native (GCC bug 105593, fixed in GCC 13). Silence only
# that warning, only on the affected compilers, for the bridge and its tests.
set(PMFRAG_EIGEN_AVX512_WORKAROUND
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-maybe-uninitialized>
  CACHE INTERNAL "")
target_compile_options(bridge PRIVATE ${PMFRAG_EIGEN_AVX512_WORKAROUND})
