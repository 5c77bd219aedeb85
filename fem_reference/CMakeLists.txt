# fem_reference: deal.II linear elasticity (static and elastodynamic) on pmfrag's specimens.
# The core (fem_reference) knows geometry, groups, constants and loads, nothing of pm's
# lattices; fem_case adapts a pm case file and the bridge's constants to it. Every use of the
# pm / bridge targets is in this file.
find_package(deal.II 9.4 REQUIRED HINTS /usr/share/cmake/deal.II)
# Debian's config names the imported targets but leaves loading them to deal_ii_setup_target;
# load them here so the targets (and their link interface: TBB, Trilinos, ...) exist.
if(NOT TARGET ${DEAL_II_TARGET_RELEASE})
  include(${DEAL_II_TARGET_CONFIG})
endif()

# pmfrag_use_dealii(target): deal.II's headers as SYSTEM (its headers do not pass our
# -Wconversion -Wshadow), its definitions and the release library. Debian's imported target
# carries no include directories, so they come from DEAL_II_INCLUDE_DIRS.
function(pmfrag_use_dealii target)
  target_include_directories(${target} SYSTEM PRIVATE ${DEAL_II_INCLUDE_DIRS})
  target_compile_definitions(${target} PRIVATE ${DEAL_II_USER_DEFINITIONS})
  target_link_libraries(${target} PRIVATE ${DEAL_II_TARGET_RELEASE})
endfunction()

add_library(fem_reference
  assembly.cpp
  dynamics.cpp
  gmsh_mesher.cpp
  material.cpp
  mesh.cpp
  point_values.cpp
  setup.cpp
  static_solve.cpp
  vtu_output.cpp
)
add_library(pmfrag::fem ALIAS fem_reference)
target_include_directories(fem_reference PUBLIC ${PROJECT_SOURCE_DIR})
pmfrag_use_dealii(fem_reference)
# pm/errors.hpp is header-only: the core uses the project's error model, not the engine.
target_link_libraries(fem_reference PRIVATE pmfrag_options)

# The pm case adapter, HDF5 output and the `fem` command (no deal.II headers).
add_library(fem_case
  case_adapter.cpp
  fem_cli.cpp
  hdf5_output.cpp
)
add_library(pmfrag::fem_case ALIAS fem_case)
target_link_libraries(fem_case PUBLIC fem_reference pmfrag::open
                      PRIVATE pmfrag_options hdf5::hdf5)

# Every program that links the FEM links libgmsh, whose own copies of Eigen's templates
# (ColPivHouseholderQR, built for generic x86-64, 16-byte alignment) are default-visibility
# weak symbols. ld then exports the executable's copies of the same templates (built with
# -march=native: AVX-512, 64-byte aligned allocations) and the dynamic linker binds gmsh's
# calls to them, so gmsh frees with one allocator what the other allocated: the heap
# corruption (signal 11, "double free or corruption") that gmsh::model::mesh::generate ended
# with on any curved outline. Keeping Eigen's symbols out of the executable's dynamic table
# lets libgmsh use its own.
target_link_options(fem_reference INTERFACE
  "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/hide_eigen.map")
