# The Python module: the package rarl (python/rarl/*.py) around the extension rarl._core
# (pybind11). build/<preset>/python is importable as it stands (PYTHONPATH=build/release/python);
# `cmake --install build/release --component python` copies the package into the system
# site-packages of the Python it was built for.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

set(RARL_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/rarl)
# NO_EXTRAS: no link-time optimisation (the libraries linked in are compiled without it anyway).
pybind11_add_module(rarl_python MODULE NO_EXTRAS module.cpp bind_task.cpp bind_envs.cpp bind_vec_game.cpp bind_policy.cpp)
set_target_properties(rarl_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${RARL_PYTHON_DIR})
target_include_directories(rarl_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rarl_python PRIVATE rarl_kinds rarl_rl fmt::fmt)
# Installed, the module finds the learner plugin beside itself.
set_target_properties(rarl_python PROPERTIES INSTALL_RPATH "$ORIGIN")

set(RARL_PYTHON_FILES __init__.py spaces.py parallel.py single.py policy.py vector.py)
foreach(f IN LISTS RARL_PYTHON_FILES)
  configure_file(rarl/${f} ${RARL_PYTHON_DIR}/${f} COPYONLY)
endforeach()

execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_paths()['platlib'])"
                OUTPUT_VARIABLE RARL_SITE_PACKAGES OUTPUT_STRIP_TRAILING_WHITESPACE)
install(TARGETS rarl_python LIBRARY DESTINATION ${RARL_SITE_PACKAGES}/rarl COMPONENT python)
install(TARGETS rarl_torch LIBRARY DESTINATION ${RARL_SITE_PACKAGES}/rarl COMPONENT python)
install(DIRECTORY ${RARL_PYTHON_DIR}/ DESTINATION ${RARL_SITE_PACKAGES}/rarl COMPONENT python FILES_MATCHING PATTERN "*.py")
