rail_planner_add_test(routing_test SOURCES
  track_graph_test.cpp
  classic_dijkstra_test.cpp
  occupancy_weights_test.cpp
  goal_distance_table_test.cpp
  one_way_routing_test.cpp)
