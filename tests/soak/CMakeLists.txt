# The soak (tests/soak/soak.sh): 30 minutes by hand (`bash tests/soak/soak.sh build/bin . 1800`), 2 minutes here.
add_test(NAME soak.short
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/soak.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR} 120 --short)
set_tests_properties(soak.short PROPERTIES LABELS soak TIMEOUT 400 RUN_SERIAL ON)
