# An out-of-tree program on the INSTALLED library API, as a user would build one:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<swimcont prefix> && cmake --build build
#   SWIMCONT_PLUGIN_PATH=<prefix>/lib/swimcont/plugins build/case1_orbit
#   SWIMCONT_PLUGIN_PATH=<prefix>/lib/swimcont/plugins build/read_folder <a case-4 continue folder>
# tests/sdk_install_test.sh does exactly this.
cmake_minimum_required(VERSION 3.20)
project(external_api LANGUAGES CXX)

find_package(swimcont REQUIRED COMPONENTS api)  # swimcont::api: include/swimcont/swimcont.hpp and its libraries

add_executable(case1_orbit case1_orbit.cpp)
target_link_libraries(case1_orbit PRIVATE swimcont::api)
# The output module: a continue run's folder read back (tests/sdk_install_test.sh runs it on the
# installed swimcont's case-4 run).
add_executable(read_folder read_folder.cpp)
target_link_libraries(read_folder PRIVATE swimcont::output)
