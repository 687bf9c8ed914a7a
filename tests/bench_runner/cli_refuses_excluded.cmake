# ncsfm_bench refuses a family left out of the benchmark on purpose by name, with exit 2 and the reason:
# glc-epi (and its data_gen spelling glc_epi) because the relative pose is not estimable.
foreach(name glc-epi glc_epi)
  execute_process(COMMAND ${EXE} --families=${name} --trials=1 --out=${WORK_DIR}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "--families=${name}: exit ${rc}, expected 2\n${out}${err}")
  endif()
  if(NOT err MATCHES "family '${name}' is not benchmarked: .*not estimable")
    message(FATAL_ERROR "--families=${name}: the message does not say why:\n${err}")
  endif()
endforeach()
execute_process(COMMAND ${EXE} --families=no-such-family --trials=1 --out=${WORK_DIR}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "unknown family 'no-such-family'")
  message(FATAL_ERROR "--families=no-such-family: exit ${rc}\n${err}")
endif()
