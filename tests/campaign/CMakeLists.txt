# The campaign library with stand-in runners (no simulation: each test takes well under a second),
# and the `ferry campaign` program end to end on a tiny explicit-round campaign.
ferry_add_test(campaign_test SOURCES campaign_spec_test.cc campaign_run_test.cc campaign_coop_test.cc
               LIBS ferry::campaign ferry::scenario ferry::planning_bridge)
target_include_directories(campaign_test PRIVATE "${PROJECT_SOURCE_DIR}")

# `mpirun -n 3 ferry campaign --mpi` gives the same campaign.csv as `-j 1` (wall-time columns aside).
if(FERRY_WITH_MPI)
  add_test(NAME Campaign.MpiMatchesLocal
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/mpi_matches_local.sh" "$<TARGET_FILE:ferry>" "${MPIEXEC_EXECUTABLE}"
                   "${PROJECT_SOURCE_DIR}/assets/campaigns/tiny.yaml" "${CMAKE_CURRENT_BINARY_DIR}/mpi_matches_local")
  set_tests_properties(Campaign.MpiMatchesLocal PROPERTIES TIMEOUT 300)
endif()
