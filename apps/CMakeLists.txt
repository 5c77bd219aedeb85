add_executable(pmfrag pmfrag.cpp)
target_link_libraries(pmfrag PRIVATE pmfrag::pm pmfrag_options)
