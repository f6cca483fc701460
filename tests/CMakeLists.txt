find_package(Catch2 2 REQUIRED)
include(Catch)

add_executable(rths_tests
  main.cpp
  test_structure_case.cpp
  test_ground_motion.cpp
  test_reference_response.cpp
  test_plant.cpp
  test_sensor_noise.cpp
  test_rk4.cpp
  test_criteria.cpp
  test_converters_tustin.cpp
  test_pi_p.cpp
  test_smc.cpp
  test_simulation.cpp
  test_validation.cpp
  test_history.cpp
  test_cli.cpp
  test_study.cpp
  test_sampler.cpp
  test_statistics.cpp
  test_campaign.cpp
  test_campaign_cli.cpp
)
target_link_libraries(rths_tests PRIVATE rths_core Catch2::Catch2)
target_include_directories(rths_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(rths_tests PRIVATE ${HDF5_C_LIBRARIES} nlohmann_json::nlohmann_json fmt::fmt)
target_compile_options(rths_tests PRIVATE ${RTHS_WARNINGS})
target_compile_definitions(rths_tests PRIVATE
  RTHS_EXECUTABLE="$<TARGET_FILE:rths>"
  RTHS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(rths_tests rths)
catch_discover_tests(rths_tests)
