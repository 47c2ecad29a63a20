# Reproduce the paper (issue 6): `cmake --build BUILD --target paper` runs tools/paper/reproduce.py
# through the FMUs and the master and writes BUILD/paper/report.md with the figures; the target
# `paper-quick` uses the reduced Fig. 15 grid. Neither is part of ALL (the full grid takes minutes).
if(TARGET hsu-cosim AND TARGET hsu_fmu_fmu AND TARGET hull_fmu_fmu)
    set(paper_args
        --out ${CMAKE_BINARY_DIR}/paper
        --fmu-dir ${HSU_FMU_DIR}
        --cosim $<TARGET_FILE:hsu-cosim>
        --threads 2)
    add_custom_target(paper
        COMMAND ${HSU_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/reproduce.py ${paper_args}
        DEPENDS hsu_fmu_fmu hull_fmu_fmu hsu-cosim
        WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
        COMMENT "Reproducing the paper into ${CMAKE_BINARY_DIR}/paper"
        USES_TERMINAL VERBATIM)
    add_custom_target(paper-quick
        COMMAND ${HSU_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/reproduce.py ${paper_args} --quick
        DEPENDS hsu_fmu_fmu hull_fmu_fmu hsu-cosim
        WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
        COMMENT "Reproducing the paper (quick grid) into ${CMAKE_BINARY_DIR}/paper"
        USES_TERMINAL VERBATIM)
endif()
