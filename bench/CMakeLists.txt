# CPU benchmarks (Google Benchmark): host-side costs that tests must not time, e.g. building the
# 3.4M-light scene. `build/bench/restir_cpu_bench --benchmark_format=json`. The GPU benchmark is
# `restir bench` (src/app/render_command.cpp), driven on the device machine by device_bench.sh.
find_package(benchmark REQUIRED)
add_executable(restir_cpu_bench cpu_bench.cpp)
target_link_libraries(restir_cpu_bench PRIVATE restir_core benchmark::benchmark benchmark::benchmark_main)
target_compile_options(restir_cpu_bench PRIVATE ${RESTIR_WARNINGS})
