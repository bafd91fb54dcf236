# An out-of-tree model plugin, built against an INSTALLED swimcont, as a user would build one:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<swimcont prefix> && cmake --build build
#   SWIMCONT_PLUGIN_PATH=$PWD/build swimcont simulate external_duffing.yaml
# tests/sdk_install_test.sh does exactly this.
cmake_minimum_required(VERSION 3.20)
project(external_duffing LANGUAGES CXX)

# The SDK alone: its headers (model ABI, model_sdk.hpp), Eigen and swimcont_add_model; none of
# the library API's dependencies (tests/sdk_install_test.sh configures it without them).
find_package(swimcont REQUIRED COMPONENTS sdk)

# Builds swimcont_model_external_duffing.so, which swimcont finds by the name external_duffing.
swimcont_add_model(external_duffing_plugin NAME external_duffing SOURCES external_duffing.cpp)
