# A project of its own that uses an installed Gouge (docs/install.md):
#   cmake -S examples/downstream -B build-downstream -DCMAKE_PREFIX_PATH=<Gouge's prefix>
#   cmake --build build-downstream && build-downstream/gouge_downstream out/
# It needs only the engine and the coarse-graining: no deal.II, no Ceres.
cmake_minimum_required(VERSION 3.25)
project(gouge_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Gouge 0.2 REQUIRED COMPONENTS dem homogenization)

add_executable(gouge_downstream main.cpp)
target_link_libraries(gouge_downstream PRIVATE Gouge::dem Gouge::homogenization)
