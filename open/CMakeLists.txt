# pm_open: the one way into a case (open/open_case.hpp). Above the engine's layers and the
# bridge: a case file, text or table read by pm_case, its bond targets resolved by
# bridge_case, the plan built by pm_run; or a plan resumed from a checkpoint (pm_output).
add_library(pm_open open_case.cpp)
add_library(pmfrag::open ALIAS pm_open)
target_link_libraries(pm_open PUBLIC pmfrag::pm pmfrag::bridge_case PRIVATE pmfrag_options)
