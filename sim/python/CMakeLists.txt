# The Python module `gearsim`: gearsim/__init__.py (the API and its documentation) over _gearsim
# (bindings.cc). The build tree holds both in build/python/gearsim/, so PYTHONPATH=build/python
# imports it; `cmake --install` puts them in GEARSIM_PYTHON_INSTALL_DIR/gearsim/.
pybind11_add_module(_gearsim NO_EXTRAS bindings.cc)
gearsim_target_defaults(_gearsim)
target_link_libraries(_gearsim PRIVATE gearsim_core gearsim_scenario gearsim_run gearsim_analysis
                                       gearsim_batch)
set_target_properties(_gearsim PROPERTIES LIBRARY_OUTPUT_DIRECTORY
                                          ${PROJECT_BINARY_DIR}/python/gearsim)
configure_file(gearsim/__init__.py ${PROJECT_BINARY_DIR}/python/gearsim/__init__.py COPYONLY)
install(TARGETS _gearsim LIBRARY DESTINATION ${GEARSIM_PYTHON_INSTALL_DIR}/gearsim)
install(FILES gearsim/__init__.py DESTINATION ${GEARSIM_PYTHON_INSTALL_DIR}/gearsim)
