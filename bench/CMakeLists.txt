add_executable(bench_game bench_game.cpp)
target_link_libraries(bench_game PRIVATE rarl_grid benchmark::benchmark)

add_executable(bench_train bench_train.cpp)
target_link_libraries(bench_train PRIVATE rarl_kinds)

add_executable(bench_assembly bench_assembly.cpp)
target_link_libraries(bench_assembly PRIVATE rarl_assembly benchmark::benchmark fmt::fmt)

add_executable(bench_nominal bench_nominal.cpp)
target_link_libraries(bench_nominal PRIVATE rarl_assembly)

# A load generator for `rarl serve` over loopback HTTP (scripts/bench_serve.sh starts both).
add_executable(bench_serve bench_serve.cpp)
target_link_libraries(bench_serve PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
# Misbehaving clients against `rarl serve` (scripts/bench_serve.sh --abuse starts both).
add_executable(bench_serve_abuse bench_serve_abuse.cpp)
target_link_libraries(bench_serve_abuse PRIVATE PkgConfig::HTTPLIB)

add_executable(bench_graph bench_graph.cpp)
target_link_libraries(bench_graph PRIVATE rarl_kinds)
