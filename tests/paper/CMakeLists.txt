# Guard tests of the paper's results (issue 6), through the FMUs; test names start with "Paper".
#   PaperAnalysis      tools/paper's analysis on synthetic data with closed-form answers (no FMU)
#   PaperHsuClaims     Table 1, Fig. 7 ordering and cavitation, Fig. 8 knee, through hsu.fmu (FMPy)
#   PaperFig15Reduced  a reduced Fig. 15 through hsu-cosim: the optimum's shift with the terrain
# They need ${HSU_PYTHON} (the venv of tools/setup.sh, with FMPy) and the built FMUs.
add_test(NAME PaperAnalysis COMMAND ${HSU_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_analysis.py)
set_tests_properties(PaperAnalysis PROPERTIES TIMEOUT 60 LABELS "paper;python")

if(TARGET hsu-cosim AND TARGET hsu_fmu_fmu AND TARGET hull_fmu_fmu)
    add_test(NAME PaperHsuClaims
        COMMAND ${HSU_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_hsu_claims.py --fmu-dir ${HSU_FMU_DIR})
    add_test(NAME PaperFig15Reduced
        COMMAND ${HSU_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_fig15_reduced.py
            --cosim $<TARGET_FILE:hsu-cosim> --fmu-dir ${HSU_FMU_DIR}
            --out ${CMAKE_CURRENT_BINARY_DIR}/fig15_reduced --threads 2 --sweep-duration 25)
    set_tests_properties(PaperHsuClaims PROPERTIES TIMEOUT 120 LABELS "paper;python")
    # ten vehicle points of 25 s on two threads; PROCESSORS 2 keeps ctest --parallel from
    # running it beside other heavy tests
    set_tests_properties(PaperFig15Reduced PROPERTIES TIMEOUT 300 PROCESSORS 2
        LABELS "paper;python")
endif()
