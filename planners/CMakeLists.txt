add_library(catchsim_planners
  src/ball.cpp
  src/catch_problem.cpp
  src/planner.cpp
  src/discrete_search.cpp
  src/sqp.cpp
  src/estimation.cpp)
add_library(catchsim::planners ALIAS catchsim_planners)
target_include_directories(catchsim_planners PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(catchsim_planners
  PUBLIC catchsim::robot
  PRIVATE NLopt::nlopt)
