# Vehicle suite (model library, equations, integrators): sources added here.
railval_add_test(simulation_vehicle_library_tests SOURCES vehicle/model_library_test.cpp vehicle/parameter_registry_test.cpp DEPS railval::simulation)
target_compile_definitions(simulation_vehicle_library_tests PRIVATE
  RAILVAL_VEHICLES_DIR="${PROJECT_SOURCE_DIR}/datasets/vehicles"
  RAILVAL_PROFILES_DIR="${PROJECT_SOURCE_DIR}/datasets/profiles"
  RAILVAL_CONTACT_TABLES_DIR="${PROJECT_SOURCE_DIR}/datasets/contact")

# Vehicle equations, integrators and analyses (hard-coded test vehicles).
railval_add_test(simulation_vehicle_tests
  SOURCES
    vehicle/critical_speed_test.cpp
    vehicle/freight_wagon_test.cpp
    vehicle/friction_element_test.cpp
    vehicle/integrators_test.cpp
    vehicle/kinematic_oscillation_test.cpp
    vehicle/linear_analysis_test.cpp
    vehicle/step_convergence_test.cpp
    vehicle/stick_slip_friction_test.cpp
    vehicle/track_support_test.cpp
    vehicle/vehicle_dynamics_test.cpp
  DEPS railval::simulation railval_test_allocation_counter
  # The freight searches: 150 s simulated each, over 15 min under ASan; the
  # same code runs there in the shorter freight tests. The library
  # vehicles' and the regularised wagon's Zhai-against-RK4 checks: 5-8 min
  # each under ASan; the test car's run there, and the regularised law's
  # element in friction_element_test. The linear search on the DYTSI table
  # and the rigid bogie's kinematic oscillation: 3 min each under ASan; the
  # same linear search and kick response run there on the profiles' table,
  # the kinematic oscillation on the free wheelset. The loaded wagon's
  # steady curving (6 min under ASan): the empty wagon runs the same
  # three-piece-bogie code there.
  # The step study: every step and RK4, minutes per vehicle; its checks at
  # the default step (a search each, ~10-30 s) are long.
  EXTENDED "*StepConvergence.Study*"
  LONG "*StepConvergenceAtDefault.*:StepConvergenceIssueCase.*:*DisturbanceCriticalSpeed*:*LimitCycleCriticalSpeed*:Library/ZhaiStepTest*:Locomotive/ZhaiStepTest*:RegularisedWagon/ZhaiStepTest*:CriticalSpeedTest.OnTheDytsiTable*:KinematicOscillationTest.RigidBogieFollowsKlingel:*SteadyCurvingAt90KmhOnSeed001sCurve/*:*ShortDisturbanceRunDecays/Loaded:Car/ZhaiStepTest.ZhaiAgreesWithRungeKutta/1:CriticalSpeedTest.HuntingCycleFollowedDownInSpeed:CantDeficiency/SteadyCurvingTest.LateralWheelForcesBalanceTheCentrifugalForce/1:CantDeficiency/SteadyCurvingTest.LateralWheelForcesBalanceTheCentrifugalForce/2")
target_include_directories(simulation_vehicle_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/vehicle)
target_compile_definitions(simulation_vehicle_tests PRIVATE
  RAILVAL_PROFILES_DIR="${PROJECT_SOURCE_DIR}/datasets/profiles"
  RAILVAL_VEHICLES_DIR="${PROJECT_SOURCE_DIR}/datasets/vehicles"
  RAILVAL_CASES_DIR="${PROJECT_SOURCE_DIR}/datasets/cases"
  RAILVAL_CONTACT_TABLES_DIR="${PROJECT_SOURCE_DIR}/datasets/contact")
