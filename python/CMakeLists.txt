# The Python package: _catchsim (pybind11) beside catchsim/__init__.py, in build/python/catchsim so
# that PYTHONPATH=<build>/python imports it, and installed into the prefix's site-packages.
# Debian's python3, for which python3-numpy and python3-pytest are installed, unless told otherwise:
# a pyenv or conda python first on PATH would have neither.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
# NumPy is the binding's only Python dependency at run time; pybind11 needs none of its headers, so
# pip's isolated build (SKBUILD) does without it.
if(SKBUILD)
  find_package(Python3 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
else()
  find_package(Python3 3.9 COMPONENTS Interpreter Development.Module NumPy REQUIRED)
endif()
find_package(pybind11 2.6 CONFIG REQUIRED)

set(CATCHSIM_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/catchsim)
# NO_EXTRAS: no LTO (its serial-LTRANS warning) and no stripping, as the rest of the build.
pybind11_add_module(_catchsim MODULE NO_EXTRAS src/module.cpp src/engine.cpp src/keyword_options.cpp)
# The commands' own headers (cli.hpp, commands/) live beside them in engine/app.
target_include_directories(_catchsim PRIVATE ${PROJECT_SOURCE_DIR}/engine/app)
target_link_libraries(_catchsim PRIVATE catchsim::app catchsim::warnings)
set_target_properties(_catchsim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CATCHSIM_PYTHON_DIR})
foreach(file __init__.py _engine.py envs.py __init__.pyi)
  configure_file(catchsim/${file} ${CATCHSIM_PYTHON_DIR}/${file} COPYONLY)
endforeach()
file(TOUCH ${CATCHSIM_PYTHON_DIR}/py.typed)

if(SKBUILD)
  # pip install . (pyproject.toml): the package at the wheel's root, the assets in the environment's
  # share/catchsim (where catchsim.assets_dir() and the program look) and the program in its bin/.
  set(CATCHSIM_PYTHON_INSTALL_DIR catchsim)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/ DESTINATION ${SKBUILD_DATA_DIR}/share/catchsim/assets
          COMPONENT python)
  install(TARGETS catchsim RUNTIME DESTINATION ${SKBUILD_SCRIPTS_DIR} COMPONENT python)
else()
  set(CATCHSIM_PYTHON_INSTALL_DIR
      ${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages/catchsim)
endif()
install(TARGETS _catchsim LIBRARY DESTINATION ${CATCHSIM_PYTHON_INSTALL_DIR} COMPONENT python)
install(FILES catchsim/__init__.py catchsim/_engine.py catchsim/envs.py catchsim/__init__.pyi ${CATCHSIM_PYTHON_DIR}/py.typed
        DESTINATION ${CATCHSIM_PYTHON_INSTALL_DIR} COMPONENT python)

if(CATCHSIM_BUILD_TESTS AND NOT CATCHSIM_SANITIZE)
  add_test(NAME python_pytest
           COMMAND Python3::Interpreter -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CATCHSIM_BIN=$<TARGET_FILE:catchsim>;PYTHONDONTWRITEBYTECODE=1;CATCHSIM_EXAMPLE_PLUGIN=$<TARGET_FILE:catchsim_example_plugin>;CATCHSIM_THROWING_PLUGIN=$<TARGET_FILE:catchsim_plugin_spoiled>")
  # Gymnasium's checker and vector environments on catchsim.envs, with the pinned gymnasium.
  add_test(NAME gymnasium_env
           COMMAND ${CMAKE_SOURCE_DIR}/tests/gymnasium_test.sh ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR}/python ${PROJECT_BINARY_DIR}/gymnasium-harness)
  set_tests_properties(gymnasium_env PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
