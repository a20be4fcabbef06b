# The Python module `explora` (docs/python.md): the compiled part `_explora` and the package's
# Python files, laid out in the build tree as build/python/explora/ (PYTHONPATH=build/python)
# and installed into a prefix's site-packages by cmake --install.
# NO_EXTRAS: no -flto (GCC LTO objects and lld do not mix) and no stripping
pybind11_add_module(explora_python MODULE NO_EXTRAS
  src/module.cpp src/errors.cpp src/run.cpp src/columns.cpp src/database.cpp src/render_image.cpp
  src/python_strategy.cpp)
set_target_properties(explora_python PROPERTIES OUTPUT_NAME _explora
  LIBRARY_OUTPUT_DIRECTORY ${EXPLORA_PYTHON_BUILD_DIR}/explora)
target_link_libraries(explora_python PRIVATE explora::engine explora::render explora_options)

set(EXPLORA_PYTHON_FILES explora/__init__.py explora/errors.py explora/strategies.py)
foreach(file ${EXPLORA_PYTHON_FILES})
  configure_file(${file} ${EXPLORA_PYTHON_BUILD_DIR}/${file} COPYONLY)
endforeach()

# lib/python3/dist-packages under the prefix, Debian's layout for its python3 (a prefix other
# than /usr or /usr/local is put on PYTHONPATH; docs/python.md)
set(EXPLORA_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING "where cmake --install puts the explora package, under the prefix")
install(TARGETS explora_python LIBRARY DESTINATION ${EXPLORA_PYTHON_INSTALL_DIR}/explora)
install(FILES ${EXPLORA_PYTHON_FILES} DESTINATION ${EXPLORA_PYTHON_INSTALL_DIR}/explora)
