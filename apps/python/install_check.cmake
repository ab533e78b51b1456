# ctest python_install: `cmake --install` into a scratch prefix, then Debian's interpreter imports the module
# from the prefix's site-packages (PYTHONPATH set to it, as the default prefix /usr/local needs no PYTHONPATH)
# and finds its stub beside it. Run from a directory without the build tree's module.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "install failed: ${rc}")
endif()
set(site ${WORK_DIR}/prefix/${SITE_DIR})
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${site} LD_PRELOAD=${PRELOAD} ${PYTHON}
          -c "import os, t3tune; assert os.path.dirname(t3tune.__file__) == '${site}', t3tune.__file__; assert os.path.exists(os.path.join('${site}', 't3tune.pyi')); print(t3tune.Model.grid('t3', ['e1'], [(-1.0, 1.0)], [3]))"
  WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "importing the installed module failed: ${rc}")
endif()
