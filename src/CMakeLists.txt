# One library per layer, data flowing one way: util <- task <- game <- solve <- rl <- eval <- report <- cli
# (the learner trains against the solver's worst-case human).
add_library(rarl_util STATIC util/input_error.cpp util/suggest.cpp util/text_file.cpp util/yaml_reader.cpp
                             util/atomic_file.cpp)
target_include_directories(rarl_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rarl_util PUBLIC yaml-cpp)

# The case study is compiled in from tasks/workcell.yaml, so the file and the default agree.
set(RARL_WORKCELL_YAML ${PROJECT_SOURCE_DIR}/tasks/workcell.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${RARL_WORKCELL_YAML})
file(READ ${RARL_WORKCELL_YAML} RARL_BUILTIN_TASK_YAML)
configure_file(task/builtin_task_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_task_text.cpp @ONLY)

add_library(rarl_task STATIC task/task.cpp task/task_loader.cpp task/task_writer.cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_task_text.cpp
                             task/assembly_task.cpp task/assembly_loader.cpp task/task_file.cpp task/product_import.cpp)
target_link_libraries(rarl_task PUBLIC rarl_util PRIVATE fmt::fmt)

add_library(rarl_game STATIC game/action.cpp game/layout.cpp game/episode.cpp game/game.cpp game/vec_game.cpp
                             game/assembly/assembly_action.cpp game/assembly/assembly_layout.cpp
                             game/assembly/assembly_rules.cpp game/assembly/assembly_game.cpp
                             game/assembly/assembly_vec_game.cpp game/assembly/assembly_humans.cpp game/assembly/schedule.cpp)
target_link_libraries(rarl_game PUBLIC rarl_task PRIVATE fmt::fmt)

# Exact values, bounds and baselines of assembly tasks; the game knows nothing of it.
add_library(rarl_solve STATIC solve/exact_solver.cpp solve/plan.cpp solve/baselines.cpp solve/bounds.cpp solve/milp.cpp
                             solve/values.cpp)
target_link_libraries(rarl_solve PUBLIC rarl_game PRIVATE fmt::fmt PkgConfig::CBC)

# libtorch is compiled in learner.cpp alone: its headers take half a minute per file.
set(RARL_LEARNER rl/learner.cpp)
if(RARL_BUILD_FUZZ)
  # Clang cannot compile the libtorch headers as C++20 (libstdc++'s constexpr vector of the
  # incomplete c10::IValue), so the fuzz build links learner.cpp compiled by GCC, uninstrumented.
  set(RARL_LEARNER ${CMAKE_CURRENT_BINARY_DIR}/learner_gcc.o)
  set(torch_defs)
  foreach(t torch_cpu glog::glog gflags)
    if(TARGET ${t})
      get_target_property(d ${t} INTERFACE_COMPILE_DEFINITIONS)
      if(d)
        list(APPEND torch_defs ${d})
      endif()
    endif()
  endforeach()
  list(TRANSFORM torch_defs PREPEND -D)
  set(torch_includes ${TORCH_INCLUDE_DIRS})
  list(REMOVE_ITEM torch_includes /usr/include)  # already searched; -isystem would break #include_next
  list(TRANSFORM torch_includes PREPEND -isystem)
  add_custom_command(OUTPUT ${RARL_LEARNER}
    COMMAND g++ -std=c++20 -O2 -g -fPIC ${TORCH_CXX_FLAGS} ${torch_defs} -I${CMAKE_CURRENT_SOURCE_DIR} ${torch_includes}
            -MD -MF ${RARL_LEARNER}.d -c ${CMAKE_CURRENT_SOURCE_DIR}/rl/learner.cpp -o ${RARL_LEARNER}
    DEPENDS rl/learner.cpp DEPFILE ${RARL_LEARNER}.d
    COMMENT "Compiling rl/learner.cpp with GCC (libtorch)" VERBATIM)
endif()
add_library(rarl_rl STATIC rl/train_config.cpp rl/rollout_buffer.cpp ${RARL_LEARNER}
                           rl/checkpoint.cpp rl/trainer.cpp rl/oracle_human.cpp)
target_link_libraries(rarl_rl PUBLIC rarl_solve PRIVATE fmt::fmt nlohmann_json::nlohmann_json ${TORCH_LIBRARIES})
target_include_directories(rarl_rl SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})

add_library(rarl_eval STATIC eval/evaluate.cpp eval/human_model.cpp eval/assembly_eval.cpp)
target_link_libraries(rarl_eval PUBLIC rarl_rl rarl_solve)

# Pictures: cairo (PNG, SVG) and giflib (GIF); Graphviz lays out precedence graphs.
add_library(rarl_canvas STATIC report/canvas.cpp report/chart.cpp)
target_include_directories(rarl_canvas PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rarl_canvas PUBLIC PkgConfig::CAIRO PRIVATE fmt::fmt)
add_library(rarl_assembly_report STATIC report/assembly_pictures.cpp)
target_link_libraries(rarl_assembly_report PUBLIC rarl_solve PRIVATE rarl_canvas PkgConfig::GVC fmt::fmt)
add_library(rarl_report STATIC report/pictures.cpp report/episode_frames.cpp report/reproduce.cpp report/assembly_study.cpp)
target_link_libraries(rarl_report PUBLIC rarl_eval PRIVATE rarl_assembly_report rarl_canvas PkgConfig::CAIRO GIF::GIF fmt::fmt nlohmann_json::nlohmann_json)

# The decision service: sessions over loaded runs, and its HTTP server (cpp-httplib).
add_library(rarl_serve STATIC serve/state_json.cpp serve/served_policy.cpp serve/sessions.cpp serve/journal.cpp
            serve/service_metrics.cpp serve/decision_service.cpp serve/http_server.cpp)
target_link_libraries(rarl_serve PUBLIC rarl_eval PRIVATE fmt::fmt nlohmann_json::nlohmann_json PkgConfig::HTTPLIB)

add_executable(rarl cli/main.cpp cli/task_options.cpp cli/task_commands.cpp cli/grid_text.cpp
                    cli/rollout_command.cpp cli/train_command.cpp cli/eval_command.cpp cli/picture_commands.cpp
                    cli/reproduce_command.cpp cli/assembly_text.cpp cli/assembly_script.cpp cli/assembly_rollout.cpp
                    cli/assembly_commands.cpp cli/assembly_picture_commands.cpp
                    cli/assembly_values_text.cpp cli/assembly_eval_command.cpp cli/serve_command.cpp)
target_link_libraries(rarl PRIVATE rarl_report rarl_assembly_report rarl_serve CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
set_target_properties(rarl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/cli)
