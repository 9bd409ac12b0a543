find_package(GTest REQUIRED)
include(GoogleTest)

# Test helpers: a temporary folder per test process, removed when it ends (tests/temp_folder.cpp).
add_library(rarl_test_support STATIC temp_folder.cpp)
target_link_libraries(rarl_test_support PUBLIC GTest::gtest)

# One executable for the library tests (fast to link, one discovery pass), one for the tests
# that run the `rarl` binary, one for those that learn, and one for the learner's own maths,
# the only one that links libtorch (the others load it, through the learner plugin, only when
# they make a learner).
add_executable(rarl_tests
  test_task_loader.cpp test_rules.cpp test_observation.cpp test_random_play.cpp test_vec_game.cpp
  test_assembly_loader.cpp test_assembly_rules.cpp test_assembly_random_play.cpp test_assembly_vec_game.cpp test_assembly_solver.cpp test_product_import.cpp
  test_bounds.cpp test_kinds.cpp kind_testbed.cpp grid_testbed.cpp assembly_testbed.cpp)
target_link_libraries(rarl_tests PRIVATE rarl_kinds rarl_test_support GTest::gtest_main)
target_compile_definitions(rarl_tests PRIVATE RARL_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(rarl_tests DISCOVERY_TIMEOUT 60)

add_executable(rarl_cli_tests test_rollout_cli.cpp test_task_cli.cpp test_train_cli.cpp test_assembly_cli.cpp
                              test_assembly_train_cli.cpp test_serve_cli.cpp test_distributed_cli.cpp)
target_link_libraries(rarl_cli_tests PRIVATE rarl_kinds rarl_test_support GTest::gtest_main nlohmann_json::nlohmann_json
                      PkgConfig::CAIRO PkgConfig::HTTPLIB)
target_compile_definitions(rarl_cli_tests PRIVATE RARL_BIN="$<TARGET_FILE:rarl>"
                           RARL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(rarl_cli_tests rarl)
gtest_discover_tests(rarl_cli_tests DISCOVERY_TIMEOUT 60)

add_executable(rarl_rl_tests test_gae.cpp test_train_config.cpp test_training.cpp test_human_models.cpp test_adversarial.cpp
                             test_pictures.cpp test_reproduce.cpp test_assembly_learning.cpp test_serve.cpp
                             test_journal.cpp test_http_server.cpp test_graph_policy.cpp test_distributed.cpp
                             test_input_moments.cpp)
target_link_libraries(rarl_rl_tests PRIVATE rarl_kinds rarl_serve rarl_test_support PkgConfig::HTTPLIB GTest::gtest_main
                      nlohmann_json::nlohmann_json fmt::fmt PkgConfig::CAIRO GIF::GIF)
target_compile_definitions(rarl_rl_tests PRIVATE RARL_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(rarl_rl_tests DISCOVERY_TIMEOUT 120)

if(TARGET rarl_torch_objects)
  add_executable(rarl_torch_tests test_ppo_loss.cpp)
  target_link_libraries(rarl_torch_tests PRIVATE rarl_torch_objects rarl_rl rarl_grid GTest::gtest_main)
  gtest_discover_tests(rarl_torch_tests DISCOVERY_TIMEOUT 120)
endif()

# The Python module's tests (tests/python, unittest), run with the Python it was built for.
if(RARL_BUILD_PYTHON)
  foreach(t parallel_env single_env vec_game vector_env policy task spaces ecosystem)
    add_test(NAME python.${t} COMMAND ${Python3_EXECUTABLE} -m unittest -v test_${t}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.${t} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python:${CMAKE_CURRENT_SOURCE_DIR}/python;RARL_BIN=$<TARGET_FILE:rarl>;RARL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
  # A CleanRL-style PPO in NumPy over rarl.vector_env learns the red path (about 15 s).
  add_test(NAME python.example_ppo_numpy COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/ppo_numpy.py --seed 1)
  set_tests_properties(python.example_ppo_numpy PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;OPENBLAS_NUM_THREADS=1"
                       PASS_REGULAR_EXPRESSION "greedy return -2: the red path")
  # The README's random episode runs as shown.
  add_test(NAME python.example_random_episode COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/random_episode.py)
  set_tests_properties(python.example_random_episode PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
                       PASS_REGULAR_EXPRESSION "^[0-9]+ steps; returns: robot -?[0-9.]+, human -?[0-9.]+\nBox\(0.0, 1.0, \(4, 15, 7\), float32\) Discrete\(5\)")
endif()
