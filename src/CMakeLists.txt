# One library per layer, data flowing one way: util <- core <- rl, report, serve <- kinds <- cli.
# core holds the vocabulary every layer speaks with a kind of task (core/kind.hpp); each kind
# (src/kinds/KIND/) implements it and registers itself, so only the programs link the kinds in.
add_library(rarl_util STATIC util/input_error.cpp util/suggest.cpp util/text_file.cpp util/text_wrap.cpp
                             util/yaml_reader.cpp util/atomic_file.cpp util/shared_library.cpp util/deep_stack.cpp)
target_include_directories(rarl_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rarl_util PUBLIC yaml-cpp Threads::Threads ${CMAKE_DL_LIBS})

# The case study is compiled in from tasks/workcell.yaml, so the file and the default agree.
set(RARL_WORKCELL_YAML ${PROJECT_SOURCE_DIR}/tasks/workcell.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${RARL_WORKCELL_YAML})
file(READ ${RARL_WORKCELL_YAML} RARL_BUILTIN_TASK_YAML)
configure_file(core/builtin_task_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_task_text.cpp @ONLY)

add_library(rarl_core STATIC core/agents.cpp core/json.cpp core/kind_registry.cpp core/run_folder.cpp core/served_run.cpp
                             core/task_file.cpp core/train_config.cpp core/vec_game.cpp
                             ${CMAKE_CURRENT_BINARY_DIR}/builtin_task_text.cpp)
target_link_libraries(rarl_core PUBLIC rarl_util nlohmann_json::nlohmann_json PRIVATE fmt::fmt)

# The learner's network and maths (libtorch) are a plugin, librarl_torch.so, loaded on first use
# (rl/learner.hpp): the programs do not link libtorch, whose loading costs most of a second.
set(RARL_PLUGIN_DIR ${CMAKE_BINARY_DIR}/lib)
if(RARL_BUILD_FUZZ)
  # Clang cannot compile the libtorch headers as C++20 (libstdc++'s constexpr vector of the
  # incomplete c10::IValue), so the fuzz build makes the plugin with GCC, uninstrumented.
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
  set(plugin ${RARL_PLUGIN_DIR}/librarl_torch.so)
  set(plugin_objects)
  foreach(source torch_learner torch_collective)
    set(object ${CMAKE_CURRENT_BINARY_DIR}/${source}.gcc.o)
    add_custom_command(OUTPUT ${object}
      COMMAND g++ -std=c++20 -O2 -g -fPIC -fvisibility=hidden ${TORCH_CXX_FLAGS} ${torch_defs} -DUSE_C10D_GLOO
              -I${CMAKE_CURRENT_SOURCE_DIR} ${torch_includes} -MD -MF ${object}.d
              -c ${CMAKE_CURRENT_SOURCE_DIR}/rl/${source}.cpp -o ${object}
      DEPENDS rl/${source}.cpp DEPFILE ${object}.d
      COMMENT "Compiling ${source}.cpp of the learner plugin (libtorch) with GCC" VERBATIM)
    list(APPEND plugin_objects ${object})
  endforeach()
  add_custom_command(OUTPUT ${plugin}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${RARL_PLUGIN_DIR}
    COMMAND g++ -shared ${plugin_objects} -o ${plugin} -ltorch -ltorch_cpu -lc10 -lgloo
    DEPENDS ${plugin_objects}
    COMMENT "Linking the learner plugin with GCC" VERBATIM)
  add_custom_target(rarl_torch ALL DEPENDS ${plugin})
else()
  # c10d's Gloo process group is declared only under USE_C10D_GLOO (Debian's libtorch_cpu has it).
  add_library(rarl_torch_objects OBJECT rl/torch_learner.cpp rl/torch_collective.cpp)
  set_source_files_properties(rl/torch_collective.cpp PROPERTIES COMPILE_DEFINITIONS USE_C10D_GLOO)
  set_target_properties(rarl_torch_objects PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(rarl_torch_objects PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(rarl_torch_objects SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
  target_compile_options(rarl_torch_objects PUBLIC ${TORCH_CXX_FLAGS})
  target_link_libraries(rarl_torch_objects PUBLIC ${TORCH_LIBRARIES} gloo nlohmann_json::nlohmann_json)
  add_library(rarl_torch MODULE $<TARGET_OBJECTS:rarl_torch_objects>)
  target_link_libraries(rarl_torch PRIVATE ${TORCH_LIBRARIES})
  set_target_properties(rarl_torch PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${RARL_PLUGIN_DIR})
endif()

add_library(rarl_rl STATIC rl/rollout_buffer.cpp rl/checkpoint.cpp rl/learner_plugin.cpp rl/rendezvous.cpp rl/trained_run.cpp
                           rl/trainer.cpp)
target_link_libraries(rarl_rl PUBLIC rarl_core PRIVATE fmt::fmt)
add_dependencies(rarl_rl rarl_torch)
target_compile_definitions(rarl_rl PRIVATE RARL_PLUGIN_DIR="${RARL_PLUGIN_DIR}")

# Pictures every kind draws with: cairo (PNG, SVG); the returns of any run (Figure 3).
add_library(rarl_report STATIC report/canvas.cpp report/chart.cpp report/returns_plot.cpp)
target_link_libraries(rarl_report PUBLIC rarl_util PkgConfig::CAIRO PRIVATE fmt::fmt nlohmann_json::nlohmann_json)

# The decision service: sessions over loaded runs, its journal, and its HTTP server (epoll).
add_library(rarl_serve STATIC serve/served_policy.cpp serve/journal.cpp serve/service_metrics.cpp serve/decision_service.cpp
                              serve/http_request.cpp serve/http_server.cpp)
target_link_libraries(rarl_serve PUBLIC rarl_rl PRIVATE fmt::fmt)

# The kinds of task. Each library holds a kind's every part but its Kind, which rarl_kinds
# compiles into each program that links it: the Kinds register themselves before main, and an
# object library's files are always linked (a static library's unreferenced ones would not be).
add_library(rarl_grid STATIC
  kinds/grid/grid_task.cpp kinds/grid/grid_loader.cpp kinds/grid/grid_writer.cpp kinds/grid/grid_text.cpp
  kinds/grid/grid_action.cpp kinds/grid/grid_layout.cpp kinds/grid/grid_rules.cpp kinds/grid/grid_game.cpp
  kinds/grid/grid_vec_game.cpp kinds/grid/grid_environment.cpp kinds/grid/grid_humans.cpp kinds/grid/grid_eval.cpp
  kinds/grid/grid_eval_text.cpp kinds/grid/grid_rollout.cpp kinds/grid/grid_pictures.cpp kinds/grid/grid_frames.cpp
  kinds/grid/grid_reproduction.cpp kinds/grid/grid_state_json.cpp kinds/grid/grid_service.cpp)
target_link_libraries(rarl_grid PUBLIC rarl_core rarl_rl rarl_report PRIVATE fmt::fmt PkgConfig::CAIRO GIF::GIF)

# The assembly kind, its exact solver (kinds/assembly/solve/: CBC for the MILP, loaded when a
# programme is first solved, so not linked) and its pictures (Graphviz lays out precedence graphs).
foreach(lib IN LISTS CBC_LINK_LIBRARIES)
  if(lib MATCHES "libCbcSolver")
    file(REAL_PATH ${lib} RARL_CBC_LIBRARY)
  endif()
endforeach()
if(NOT RARL_CBC_LIBRARY)
  message(FATAL_ERROR "CBC's libCbcSolver was not found (coinor-libcbc-dev)")
endif()
add_library(rarl_assembly STATIC
  kinds/assembly/assembly_task.cpp kinds/assembly/assembly_loader.cpp kinds/assembly/product_import.cpp
  kinds/assembly/assembly_text.cpp kinds/assembly/assembly_action.cpp kinds/assembly/assembly_layout.cpp kinds/assembly/assembly_graph_input.cpp kinds/assembly/training_products.cpp kinds/assembly/assembly_teacher.cpp
  kinds/assembly/assembly_rules.cpp kinds/assembly/assembly_game.cpp kinds/assembly/assembly_vec_game.cpp
  kinds/assembly/assembly_humans.cpp kinds/assembly/schedule.cpp kinds/assembly/assembly_script.cpp
  kinds/assembly/assembly_environment.cpp kinds/assembly/assembly_rollout.cpp
  kinds/assembly/solve/exact_solver.cpp kinds/assembly/solve/plan.cpp kinds/assembly/solve/baselines.cpp
  kinds/assembly/solve/bounds.cpp kinds/assembly/solve/milp.cpp kinds/assembly/solve/nominal_search.cpp kinds/assembly/solve/values.cpp
  kinds/assembly/oracle_human.cpp kinds/assembly/assembly_eval.cpp kinds/assembly/assembly_values_text.cpp
  kinds/assembly/assembly_eval_text.cpp kinds/assembly/assembly_pictures.cpp kinds/assembly/assembly_study.cpp
  kinds/assembly/assembly_state_json.cpp kinds/assembly/assembly_service.cpp)
target_link_libraries(rarl_assembly PUBLIC rarl_core rarl_rl rarl_report PRIVATE fmt::fmt PkgConfig::GVC)
target_include_directories(rarl_assembly SYSTEM PRIVATE ${CBC_INCLUDE_DIRS})
target_compile_definitions(rarl_assembly PRIVATE RARL_CBC_LIBRARY="${RARL_CBC_LIBRARY}")

add_library(rarl_kinds OBJECT kinds/grid/grid_kind.cpp kinds/assembly/assembly_kind.cpp)
target_link_libraries(rarl_kinds PUBLIC rarl_grid rarl_assembly PRIVATE fmt::fmt)

add_executable(rarl cli/main.cpp cli/usage_error.cpp cli/task_options.cpp cli/task_commands.cpp cli/rollout_command.cpp cli/train_command.cpp cli/rank_launcher.cpp
                    cli/eval_command.cpp cli/picture_commands.cpp cli/reproduce_command.cpp cli/serve_command.cpp
                    cli/assembly/assembly_commands.cpp cli/assembly/assembly_picture_commands.cpp)
target_link_libraries(rarl PRIVATE rarl_kinds rarl_serve CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
set_target_properties(rarl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/cli)
