# FCL 0.7 (libfcl-dev): the peer of bench_collision (distance, overlap, continuous collision).
if(TARGET bench_collision)
  find_package(fcl REQUIRED)
  target_link_libraries(bench_collision PRIVATE fcl)
  target_compile_definitions(bench_collision PRIVATE ORTHOSET_HAVE_FCL=1)
endif()
