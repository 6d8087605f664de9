# A project outside trajfuse that uses the installed package, as a vehicle
# stack would: find_package(trajfuse) and link trajfuse::predictor, nothing else.
cmake_minimum_required(VERSION 3.25)
project(trajfuse_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(trajfuse 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE trajfuse::predictor)
