# Sources of simulation/vehicle/ (model library, equations, integrators).
set(RAILVAL_SIMULATION_VEHICLE_SOURCES)
list(APPEND RAILVAL_SIMULATION_VEHICLE_SOURCES
  vehicle/src/static_preload.cpp
  vehicle/src/suspension_forces.cpp
  vehicle/src/three_piece_bogie.cpp
  vehicle/src/two_axle_bogie.cpp
  vehicle/src/vehicle_type.cpp)
list(APPEND RAILVAL_SIMULATION_VEHICLE_SOURCES
  vehicle/src/critical_speed.cpp
  vehicle/src/critical_speed_step_check.cpp
  vehicle/src/integrators.cpp
  vehicle/src/linear_analysis.cpp
  vehicle/src/static_equilibrium.cpp
  vehicle/src/track_input.cpp
  vehicle/src/vehicle_dynamics.cpp
  vehicle/src/speed_profile.cpp
  vehicle/src/vehicle_channels.cpp
  vehicle/src/vehicle_stepping.cpp)
list(APPEND RAILVAL_SIMULATION_VEHICLE_SOURCES vehicle/src/model_library.cpp
  vehicle/src/parameter_registry.cpp vehicle/src/three_piece_bogie_reader.cpp)
