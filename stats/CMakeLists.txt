# The statistics of correlated series (block average, correlation time, moving-block
# bootstrap): one implementation for dem/, homogenization/ and coupling/.
add_library(gouge_stats correlated_series.cpp)
target_include_directories(gouge_stats PUBLIC ${GOUGE_INCLUDE_DIRS})
target_link_libraries(gouge_stats PRIVATE gouge_warnings)
