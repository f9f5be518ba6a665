# The Python package sss_slam: a pybind11 module (_core) over the library, plus the pure-Python
# wrapper and type stubs. The build tree holds an importable package in ${SSS_PYTHON_DIR}
# (PYTHONPATH=build/python); `cmake --install` puts it into ${SSS_PYTHON_INSTALL_DIR}.
pybind11_add_module(sss_slam_core MODULE src/module.cc)
set_target_properties(sss_slam_core PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${SSS_PYTHON_DIR}/sss_slam)
target_link_libraries(sss_slam_core PRIVATE sss::pipeline sss::eval sss::report sss::sim sss::io
                                            nlohmann_json::nlohmann_json)
sss_target_settings(sss_slam_core)

set(SSS_PYTHON_FILES sss_slam/__init__.py sss_slam/__init__.pyi sss_slam/py.typed)
foreach(f ${SSS_PYTHON_FILES})
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/${f} ${SSS_PYTHON_DIR}/${f} COPYONLY)
endforeach()

install(TARGETS sss_slam_core LIBRARY DESTINATION ${SSS_PYTHON_INSTALL_DIR}/sss_slam)
install(FILES ${SSS_PYTHON_FILES} DESTINATION ${SSS_PYTHON_INSTALL_DIR}/sss_slam)
