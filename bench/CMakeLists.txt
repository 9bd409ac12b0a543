add_executable(bench_game bench_game.cpp)
target_link_libraries(bench_game PRIVATE rarl_game benchmark::benchmark)

add_executable(bench_train bench_train.cpp)
target_link_libraries(bench_train PRIVATE rarl_eval)
