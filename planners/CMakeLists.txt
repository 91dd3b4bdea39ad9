catchsim_add_library(catchsim_planners planners
  src/ball.cpp
  src/catch_problem.cpp
  src/planner.cpp
  src/plugin.cpp
  src/discrete_search.cpp
  src/sqp.cpp
  src/hybrid.cpp
  src/estimation.cpp)
target_link_libraries(catchsim_planners
  PUBLIC catchsim::robot
  PRIVATE NLopt::nlopt ${CMAKE_DL_LIBS})
