add_executable(pmfrag pmfrag.cpp)
target_link_libraries(pmfrag PRIVATE pmfrag::pm pmfrag::bridge_case pmfrag_options)
target_compile_options(pmfrag PRIVATE ${PMFRAG_EIGEN_AVX512_WORKAROUND})
