# dist: the MPI job a process belongs to (docs/scaling.md). Built with Debian's Open MPI when
# it is installed (libopenmpi-dev, scripts/install-deps.sh); without it, every process is a
# job of one rank and mpirun is refused with a message.
add_library(sslrl_dist STATIC cluster.cpp)
add_library(sslrl::dist ALIAS sslrl_dist)
target_include_directories(sslrl_dist PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sslrl_dist PUBLIC sslrl::common PRIVATE sslrl::options fmt::fmt)
if(SSLRL_MPI)
  target_link_libraries(sslrl_dist PRIVATE MPI::MPI_CXX)
  target_compile_definitions(sslrl_dist PRIVATE SSLRL_HAVE_MPI=1)
endif()
