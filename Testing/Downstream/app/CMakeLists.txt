# A tiny application built against the *installed* Deform package.
cmake_minimum_required(VERSION 3.16)
project(DeformDownstream LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(Deform REQUIRED)
add_executable(deform_downstream main.cxx)
target_link_libraries(deform_downstream PRIVATE Deform::Filters Deform::Core VTK::FiltersSources)
