# als::plan: als-plan as a library: a plan request made into a plan from
# what the aircraft flies now, published, and waited for until the tracker
# applies it.
add_library(als_plan src/plan_request.cpp src/plan_publisher.cpp)
add_library(als::plan ALIAS als_plan)
target_include_directories(als_plan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(als_plan PUBLIC als::runtime PRIVATE als::warnings)
