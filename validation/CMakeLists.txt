# validation: the workflows that see pm, bridge and fem_reference together - calibration
# (`pmfrag calibrate`), PM-vs-FEM wave validation (`pmfrag validate`) - and the record they
# leave for `pmfrag report` (report_record.hpp, doc/report.md).
find_package(nlohmann_json 3.10 REQUIRED)

add_library(validation
  report_record.cpp
  arrival.cpp
  lattice_dispersion.cpp
  wave_validation.cpp
  validate_cli.cpp
)
add_library(pmfrag::validation ALIAS validation)
target_include_directories(validation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(validation PUBLIC pmfrag::pm pmfrag::bridge_case pmfrag::fem_case
                      PRIVATE pmfrag_options nlohmann_json::nlohmann_json)
