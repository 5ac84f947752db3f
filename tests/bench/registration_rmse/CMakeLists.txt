# bench_registration_rmse: global RMSE (surface_residuals) of 1 M scan points vs a 500 k-point model,
# scan-surface build included, 1 and 2 threads (issue 5 goal: ≤ 0.3 s on 2 threads).
add_executable(bench_registration_rmse bench_registration_rmse.cpp)
target_link_libraries(bench_registration_rmse PRIVATE seampath_registration_core seampath_geometry seampath_memory Threads::Threads seampath_warnings)
