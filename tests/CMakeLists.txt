find_package(GTest REQUIRED)
include(GoogleTest)

# An MPI build for the decomposition tests alone (tools/test.sh) compiles only those: the rest
# of the suite runs from the OpenMP build.
option(ICEDEM_MPI_TESTS_ONLY "With ICEDEM_ENABLE_MPI: build only the MPI decomposition tests" OFF)
if(ICEDEM_ENABLE_MPI AND ICEDEM_MPI_TESTS_ONLY)
  add_executable(icedem_tests main.cpp)
else()
  add_executable(icedem_tests
    main.cpp
    ForceLawTest.cpp
    ContactPhysicsTest.cpp
    ContactKernelTest.cpp
    BondTest.cpp
    NeighborTest.cpp
    ConservationTest.cpp
    DeterminismTest.cpp
    BadInputTest.cpp
    BendingTest.cpp
    StructureTest.cpp
    WaterTest.cpp
    PlateTest.cpp
    HsvaTest.cpp
    LoadAnalysisTest.cpp
    RestartTest.cpp
    StateTableTest.cpp
    FloatingPlateTest.cpp
    ModelRulesTest.cpp
    IsoTest.cpp
    SweepTest.cpp
    JacketTest.cpp
    BenchTest.cpp)
endif()
if(ICEDEM_ENABLE_MPI)
  # The decomposition tests start `mpirun -np 2` and `-np 3` of the icedem binary.
  target_sources(icedem_tests PRIVATE MpiTest.cpp)
  target_compile_definitions(icedem_tests PRIVATE ICEDEM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
target_link_libraries(icedem_tests PRIVATE icedem_core GTest::gtest icedem_warnings)
target_compile_definitions(icedem_tests PRIVATE
  ICEDEM_BINARY="$<TARGET_FILE:icedem>"
  ICEDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(icedem_tests icedem)
gtest_discover_tests(icedem_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "OMP_PROC_BIND=false")

# The input surface fuzzed (tools/fuzz.py): 300 mutated case files, damaged checkpoints and
# damaged load files, each of which must end with status 0, 2, 3 or 4, never a crash or a hang.
find_program(ICEDEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(ICEDEM_PYTHON3)
  add_test(NAME Fuzz.ThreeHundredInputsEndCleanly
           COMMAND ${ICEDEM_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/fuzz.py 300 --seed 11 --jobs 1
                   --icedem $<TARGET_FILE:icedem>)
  set_tests_properties(Fuzz.ThreeHundredInputsEndCleanly PROPERTIES TIMEOUT 900)
  # tools/shielding.py on a synthetic jacket whose windowed factors are exact by construction.
  add_test(NAME Shielding.WindowedFactorsOfASyntheticJacket
           COMMAND ${ICEDEM_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/shielding_test.py ${PROJECT_SOURCE_DIR}/tools)
  set_tests_properties(Shielding.WindowedFactorsOfASyntheticJacket PROPERTIES TIMEOUT 120)
  # tools/ensemble.sh: the members' offsets, the spread at the end and after a --wall-limit stop.
  add_test(NAME Ensemble.MembersOffsetAndSpreadAfterAWallLimitStop
           COMMAND ${ICEDEM_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/ensemble_test.py ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE:icedem>)
  set_tests_properties(Ensemble.MembersOffsetAndSpreadAfterAWallLimitStop PROPERTIES TIMEOUT 300)
  # tools/device_batch.sh: a run stopped by its wall limit, packed in pieces, unpacked on a fresh
  # node (--from) and continued to its end gives the whole run's records and snapshots bit for bit.
  add_test(NAME DeviceBatch.PiecesCarryARunToAFreshNode
           COMMAND ${ICEDEM_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/device_batch_test.py ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE:icedem>)
  set_tests_properties(DeviceBatch.PiecesCarryARunToAFreshNode PROPERTIES TIMEOUT 600)
endif()
