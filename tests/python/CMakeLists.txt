# The Python module's tests (pytest, test_bindings.py), run by CTest as python.bindings.
if(TARGET mvnplan_python)
  add_test(NAME python.bindings
           COMMAND ${MVNPLAN_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.bindings PROPERTIES
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:mvnplan_python>;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;MVNPLAN_CLI=$<TARGET_FILE:mvnplan>;MVNPLAN_PYTHON=${MVNPLAN_PYTHON_EXECUTABLE}"
    TIMEOUT 300 LABELS python)
endif()
